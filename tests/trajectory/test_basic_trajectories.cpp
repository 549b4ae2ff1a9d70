#include <gtest/gtest.h>

#include <cmath>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/trajectory/circle_trajectory.hpp"
#include "mavmpc/trajectory/hover_trajectory.hpp"
#include "mavmpc/trajectory/lemniscate_trajectory.hpp"
#include "mavmpc/trajectory/step_trajectory.hpp"
#include "mavmpc/trajectory/trajectory_stats.hpp"
#include "trajectory_checks.hpp"

namespace mavmpc {
namespace {

using test::expect_derivatives_match;
using test::expect_holds_after_end;
using test::expect_start_before_zero;

TEST(HoverTrajectory, HoldsSetPoint) {
  const HoverTrajectory hover(Vec3(1.0, -2.0, 3.0), 0.5);
  for (double t : {-1.0, 0.0, 3.0, 1e6}) {
    const ReferencePoint p = hover.sample(t);
    EXPECT_EQ(p.position_m, Vec3(1.0, -2.0, 3.0));
    EXPECT_DOUBLE_EQ(p.yaw_rad, 0.5);
    EXPECT_EQ(p.velocity_mps.norm() + p.acceleration_mps2.norm() + std::abs(p.yaw_rate_radps), 0.0);
  }
  expect_derivatives_match(hover, 0.0, 5.0, 20);
  expect_holds_after_end(hover);
  EXPECT_THROW(HoverTrajectory(Vec3(std::nan(""), 0.0, 0.0), 0.0), ConfigError);
}

TEST(HoverTrajectory, WrapsYaw) {
  EXPECT_NEAR(HoverTrajectory(Vec3::Zero(), 3.0 * kPi / 2.0).sample(0.0).yaw_rad, -kPi / 2.0,
              1e-12);
}

TEST(StepTrajectory, StepsAtStepTime) {
  const StepTrajectory step(Vec3(0.0, 0.0, 1.0), 0.1, Vec3(1.0, 0.0, -0.5), 2.0, 0.2);
  EXPECT_EQ(step.sample(1.999).position_m, Vec3(0.0, 0.0, 1.0));
  EXPECT_DOUBLE_EQ(step.sample(1.999).yaw_rad, 0.1);
  EXPECT_EQ(step.sample(2.0).position_m, Vec3(1.0, 0.0, 0.5));
  EXPECT_NEAR(step.sample(2.0).yaw_rad, 0.3, 1e-15);
  EXPECT_EQ(step.sample(50.0).position_m, Vec3(1.0, 0.0, 0.5));
  EXPECT_DOUBLE_EQ(step.duration_s(), 2.0);
  // The reference is a pure step: zero derivatives away from the jump.
  expect_derivatives_match(step, 0.0, 6.0, 60, 1e-9,
                           [](double t) { return std::abs(t - 2.0) < 1e-3; });
  expect_holds_after_end(step);
  expect_start_before_zero(step);
  EXPECT_THROW(StepTrajectory(Vec3::Zero(), 0.0, Vec3::UnitX(), -1.0), ConfigError);
  EXPECT_THROW(StepTrajectory(Vec3::Zero(), 0.0, Vec3(INFINITY, 0, 0), 1.0), ConfigError);
}

CircleSettings circle_settings() {
  CircleSettings s;
  s.center_m = Vec3(1.0, 2.0, 1.5);
  s.radius_m = 2.0;
  s.speed_mps = 3.0;
  return s;
}

TEST(CircleTrajectory, ConstantSpeedOnTheCircle) {
  const CircleSettings s = circle_settings();
  const CircleTrajectory circle(s);
  for (double t = 0.0; t < 10.0; t += 0.37) {
    const ReferencePoint p = circle.sample(t);
    EXPECT_NEAR((p.position_m - s.center_m).norm(), s.radius_m, 1e-12);
    EXPECT_NEAR(p.position_m.z(), 1.5, 1e-12);
    EXPECT_NEAR(p.velocity_mps.norm(), s.speed_mps, 1e-12);
    // Centripetal acceleration v^2 / r, pointing at the centre.
    EXPECT_NEAR(p.acceleration_mps2.norm(), 9.0 / 2.0, 1e-12);
    EXPECT_NEAR(p.acceleration_mps2.normalized().dot((s.center_m - p.position_m).normalized()), 1.0,
                1e-12);
  }
  EXPECT_TRUE(circle.sample(0.0).position_m.isApprox(Vec3(3.0, 2.0, 1.5)));
  // Counter-clockwise: starts moving in +y.
  EXPECT_GT(circle.sample(0.0).velocity_mps.y(), 2.9);
  expect_derivatives_match(circle, 0.0, 10.0, 200);
  expect_start_before_zero(circle);
}

TEST(CircleTrajectory, RampStartsAndStopsAtRest) {
  CircleSettings s = circle_settings();
  s.ramp_time_s = 2.0;
  s.duration_s = 12.0;
  s.clockwise = true;
  s.start_angle_rad = 0.7;
  s.yaw_mode = YawMode::kTangent;
  const CircleTrajectory circle(s);
  EXPECT_EQ(circle.sample(0.0).velocity_mps.norm(), 0.0);
  EXPECT_EQ(circle.sample(0.0).acceleration_mps2.norm(), 0.0);
  EXPECT_NEAR(circle.sample(1.0).velocity_mps.norm(), 1.5, 1e-12);  // smoothstep(1/2) = 1/2
  EXPECT_NEAR(circle.sample(5.0).velocity_mps.norm(), 3.0, 1e-12);
  EXPECT_NEAR(circle.sample(12.0 - 1e-9).velocity_mps.norm(), 0.0, 1e-6);
  // Continuity of the phase across the ramp boundaries.
  for (double tb : {2.0, 10.0}) {
    const ReferencePoint a = circle.sample(tb - 1e-9), b = circle.sample(tb + 1e-9);
    EXPECT_LT((a.position_m - b.position_m).norm(), 1e-7);
    EXPECT_LT((a.velocity_mps - b.velocity_mps).norm(), 1e-7);
    EXPECT_LT((a.acceleration_mps2 - b.acceleration_mps2).norm(), 1e-6);
  }
  // Tangent yaw faces the direction of travel.
  const ReferencePoint p = circle.sample(5.0);
  EXPECT_NEAR(wrap_angle(p.yaw_rad - std::atan2(p.velocity_mps.y(), p.velocity_mps.x())), 0.0,
              1e-12);
  expect_derivatives_match(circle, 0.0, 12.0, 240);
  expect_holds_after_end(circle);
  expect_start_before_zero(circle);
  // Clockwise seen from above: angular momentum about +z is negative.
  EXPECT_LT((p.position_m - s.center_m).cross(p.velocity_mps).z(), 0.0);
}

TEST(CircleTrajectory, CenterAndFixedYaw) {
  CircleSettings s = circle_settings();
  s.yaw_mode = YawMode::kCenter;
  s.ramp_time_s = 1.0;
  const CircleTrajectory facing(s);
  for (double t : {0.0, 0.5, 3.3}) {
    const ReferencePoint p = facing.sample(t);
    const Vec3 to_center = s.center_m - p.position_m;
    EXPECT_NEAR(wrap_angle(p.yaw_rad - std::atan2(to_center.y(), to_center.x())), 0.0, 1e-12);
  }
  expect_derivatives_match(facing, 0.0, 8.0, 160);
  s.yaw_mode = YawMode::kFixed;
  s.yaw_rad = -1.0;
  const CircleTrajectory fixed(s);
  EXPECT_DOUBLE_EQ(fixed.sample(4.0).yaw_rad, -1.0);
  EXPECT_EQ(fixed.sample(4.0).yaw_rate_radps, 0.0);
}

TEST(CircleTrajectory, RejectsBadSettings) {
  CircleSettings s = circle_settings();
  s.radius_m = 0.0;
  EXPECT_THROW(CircleTrajectory{s}, ConfigError);
  s = circle_settings();
  s.speed_mps = -1.0;
  EXPECT_THROW(CircleTrajectory{s}, ConfigError);
  s = circle_settings();
  s.ramp_time_s = 3.0;
  s.duration_s = 5.0;
  EXPECT_THROW(CircleTrajectory{s}, ConfigError);
}

class LemniscateTest : public ::testing::TestWithParam<std::tuple<LemniscateShape, YawMode>> {};

TEST_P(LemniscateTest, DerivativesAndShape) {
  LemniscateSettings s;
  s.shape = std::get<0>(GetParam());
  s.yaw_mode = std::get<1>(GetParam());
  s.center_m = Vec3(0.5, -0.5, 2.0);
  s.size_m = 3.0;
  s.speed_mps = 2.0;
  s.ramp_time_s = 1.5;
  s.duration_s = 30.0;
  const LemniscateTrajectory eight(s);
  // Starts at rest at the crossing point; stays in the horizontal plane inside |x| <= a.
  EXPECT_LT((eight.sample(0.0).position_m - s.center_m).norm(), 1e-12);
  double max_x = 0.0;
  for (double t = 0.0; t < 30.0; t += 0.01) {
    const ReferencePoint p = eight.sample(t);
    EXPECT_NEAR(p.position_m.z(), 2.0, 1e-12);
    max_x = std::max(max_x, std::abs(p.position_m.x() - s.center_m.x()));
  }
  EXPECT_NEAR(max_x, 3.0, 1e-3);
  // Mean speed over whole laps at cruise equals speed_mps: distance over the cruise part.
  const double period = eight.lap_period_s();
  double dist = 0.0;
  const int n = 20000;
  Vec3 prev = eight.sample(1.5).position_m;
  for (int i = 1; i <= n; ++i) {
    const Vec3 cur = eight.sample(1.5 + period * i / n).position_m;
    dist += (cur - prev).norm();
    prev = cur;
  }
  EXPECT_NEAR(dist, eight.lap_length_m(), 1e-4 * eight.lap_length_m());
  EXPECT_NEAR(dist / period, 2.0, 1e-3);
  if (s.yaw_mode == YawMode::kTangent) {
    const ReferencePoint p = eight.sample(7.0);
    EXPECT_NEAR(wrap_angle(p.yaw_rad - std::atan2(p.velocity_mps.y(), p.velocity_mps.x())), 0.0,
                1e-9);
  }
  expect_derivatives_match(eight, 0.0, 30.0, 400);
  expect_holds_after_end(eight);
  expect_start_before_zero(eight);
}

INSTANTIATE_TEST_SUITE_P(ShapesAndYaw, LemniscateTest,
                         ::testing::Combine(::testing::Values(LemniscateShape::kGerono,
                                                              LemniscateShape::kBernoulli),
                                            ::testing::Values(YawMode::kFixed, YawMode::kTangent)),
                         [](const ::testing::TestParamInfo<LemniscateTest::ParamType>& info) {
                           const bool gerono = std::get<0>(info.param) == LemniscateShape::kGerono;
                           const bool fixed = std::get<1>(info.param) == YawMode::kFixed;
                           return std::string(gerono ? "Gerono" : "Bernoulli") +
                                  (fixed ? "FixedYaw" : "TangentYaw");
                         });

TEST(LemniscateTrajectory, GeronoLapLengthAndCenterYawRejected) {
  LemniscateSettings s;
  s.size_m = 1.0;
  const LemniscateTrajectory eight(s);
  // Arc length of x = sin t, y = sin t cos t over a period (numerical reference value).
  EXPECT_NEAR(eight.lap_length_m(), 6.09722, 1e-4);
  s.yaw_mode = YawMode::kCenter;
  EXPECT_THROW(LemniscateTrajectory{s}, ConfigError);
}

TEST(ReferenceHorizon, HoldsLastPointAfterEnd) {
  CircleSettings s = circle_settings();
  s.ramp_time_s = 0.5;
  s.duration_s = 3.0;
  const CircleTrajectory circle(s);
  ReferenceHorizon horizon(20, 0.1);
  circle.sample_horizon(2.5, horizon);
  ASSERT_EQ(horizon.points.size(), 21u);
  const ReferencePoint last = circle.sample(3.0);
  for (int k = 0; k <= 20; ++k) {
    const double t = 2.5 + 0.1 * k;
    EXPECT_DOUBLE_EQ(horizon.points[k].time_s, t);
    if (t > 3.0 + 1e-9) {
      EXPECT_LT((horizon.points[k].position_m - last.position_m).norm(), 1e-12);
      EXPECT_EQ(horizon.points[k].velocity_mps.norm(), 0.0);
    }
  }
  EXPECT_GT(horizon.points[1].velocity_mps.norm(), 0.0);
}

TEST(TrajectoryPeaks, CircleSpeedAndAcceleration) {
  CircleSettings s = circle_settings();
  const CircleTrajectory circle(s);
  const TrajectoryPeaks peaks = trajectory_peaks(circle, 10.0, 1e-3);
  EXPECT_NEAR(peaks.max_speed_mps, 3.0, 1e-9);
  EXPECT_NEAR(peaks.max_acceleration_mps2, 4.5, 1e-6);  // v^2 / r at cruise
  EXPECT_NEAR(peak_speed_mps(circle, 10.0), 3.0, 1e-9);
  EXPECT_NEAR(peak_acceleration_mps2(circle, 10.0), 4.5, 1e-6);
  EXPECT_THROW(trajectory_peaks(circle, 1.0, 0.0), ConfigError);
  // With a ramp the tangential acceleration adds to the centripetal one while speeding up.
  s.ramp_time_s = 1.0;
  s.duration_s = 10.0;
  const CircleTrajectory ramped(s);
  const TrajectoryPeaks rp = trajectory_peaks(ramped, 0.0);  // 0: use duration_s()
  EXPECT_NEAR(rp.max_speed_mps, 3.0, 1e-9);
  EXPECT_GT(rp.max_acceleration_mps2, 4.5);
  EXPECT_LT(rp.max_acceleration_time_s, 1.0);
  EXPECT_EQ(rp.max_yaw_rate_radps, 0.0);  // fixed yaw
}

}  // namespace
}  // namespace mavmpc
