// Take-off and landing around a trajectory (MissionTrajectory, SmoothMove): the vertical moves
// cover their distance exactly, never exceed their speed and acceleration limits, have
// derivatives that match finite differences, join the inner trajectory continuously, and report
// their phases; bad set-ups are refused with messages naming the key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/trajectory/circle_trajectory.hpp"
#include "mavmpc/trajectory/hover_trajectory.hpp"
#include "mavmpc/trajectory/mission_trajectory.hpp"
#include "trajectory_checks.hpp"

namespace mavmpc {
namespace {

std::shared_ptr<const Trajectory> loop() {
  CircleSettings c;
  c.center_m = Vec3(1.0, 2.0, 1.5);
  c.radius_m = 1.0;
  c.speed_mps = 1.0;
  c.ramp_time_s = 1.5;
  c.duration_s = 8.0;
  c.yaw_rad = 0.4;
  return std::make_shared<CircleTrajectory>(c);
}

TEST(SmoothMove, CoversTheDistanceWithinItsLimits) {
  for (const double d : {0.05, 1.5, 10.0}) {
    const SmoothMove m(d, 0.5, 1.0);
    double s = 0, v = 0, a = 0, vmax = 0, amax = 0;
    for (int i = 0; i <= 10000; ++i) {
      m.sample(m.duration_s() * i / 10000.0, &s, &v, &a);
      vmax = std::max(vmax, v);
      amax = std::max(amax, std::abs(a));
      EXPECT_GE(v, -1e-12);
    }
    m.sample(m.duration_s(), &s, &v, &a);
    EXPECT_NEAR(s, d, 1e-12) << d;
    EXPECT_NEAR(v, 0.0, 1e-12);
    EXPECT_LE(vmax, 0.5 + 1e-12);
    EXPECT_LE(amax, 1.0 + 1e-9);
    if (d > 1.0) {
      EXPECT_NEAR(vmax, 0.5, 1e-9);  // long moves cruise at the speed limit
    }
  }
}

TEST(MissionTrajectory, ClimbsFromTheGroundFliesTheLoopAndLandsBelowTheGround) {
  const auto inner = loop();
  const MissionTrajectory m(inner, 0.2, TakeoffSettings{}, LandingSettings{});
  // Take-off starts on the ground below the loop's start.
  const ReferencePoint p0 = m.sample(0.0);
  EXPECT_NEAR(
      (p0.position_m - Vec3(inner->sample(0).position_m.x(), inner->sample(0).position_m.y(), 0.2))
          .norm(),
      0.0, 1e-12);
  EXPECT_EQ(m.phase(0.0), TrajectoryPhase::kTakeoff);
  // 1.3 m at 0.5 m/s with 1 m/s^2 ramps, then 1 s hover.
  const SmoothMove climb(1.3, 0.5, 1.0);
  EXPECT_NEAR(m.mission_start_s(), climb.duration_s() + 1.0, 1e-12);
  EXPECT_EQ(m.phase(m.mission_start_s() - 1e-6), TrajectoryPhase::kTakeoff);
  EXPECT_EQ(m.phase(m.mission_start_s()), TrajectoryPhase::kFlight);
  // The inner trajectory runs on its own clock after the take-off.
  const ReferencePoint mid = m.sample(m.mission_start_s() + 3.0);
  EXPECT_NEAR((mid.position_m - inner->sample(3.0).position_m).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(mid.time_s, m.mission_start_s() + 3.0);
  // Landing: from the loop's end down to 0.2 m below the ground.
  EXPECT_EQ(m.phase(m.mission_start_s() + 8.0), TrajectoryPhase::kLanding);
  EXPECT_NEAR(m.descent_start_s(), m.mission_start_s() + 8.0 + 1.0, 1e-12);
  const ReferencePoint end = m.sample(m.duration_s() + 5.0);
  EXPECT_NEAR(end.position_m.z(), 0.0, 1e-12);  // ground 0.2 - 0.2 below it
  EXPECT_NEAR(end.yaw_rad, inner->sample(8.0).yaw_rad, 1e-12);
  // Vertical speed limits hold everywhere.
  for (double t = 0.0; t < m.duration_s(); t += 0.01) {
    const ReferencePoint p = m.sample(t);
    if (m.phase(t) == TrajectoryPhase::kTakeoff) {
      EXPECT_LE(p.velocity_mps.z(), 0.5 + 1e-12);
    }
    if (m.phase(t) == TrajectoryPhase::kLanding) {
      EXPECT_GE(p.velocity_mps.z(), -0.3 - 1e-12);
    }
  }
  // Continuous position everywhere (the joins included) and derivatives that match.
  for (double t = 0.0; t < m.duration_s(); t += 0.001) {
    EXPECT_LT((m.sample(t + 0.001).position_m - m.sample(t).position_m).norm(), 0.0021) << t;
  }
  test::expect_derivatives_match(m, 0.0, m.duration_s(), 400, 1e-4, [&](double t) {
    return std::abs(t - m.mission_start_s()) < 1e-3 || std::abs(t - m.descent_start_s()) < 1e-3;
  });
  test::expect_holds_after_end(m);
}

TEST(MissionTrajectory, TakeoffOnlyOrLandingOnly) {
  const MissionTrajectory up(loop(), 0.0, TakeoffSettings{}, std::nullopt);
  EXPECT_EQ(up.phase(up.duration_s() + 10.0), TrajectoryPhase::kFlight);
  EXPECT_NEAR(up.duration_s(), up.mission_start_s() + 8.0, 1e-12);
  const MissionTrajectory down(loop(), 0.0, std::nullopt, LandingSettings{});
  EXPECT_EQ(down.mission_start_s(), 0.0);
  EXPECT_EQ(down.phase(0.0), TrajectoryPhase::kFlight);
  EXPECT_NEAR((down.sample(2.0).position_m - loop()->sample(2.0).position_m).norm(), 0.0, 1e-12);
}

TEST(MissionTrajectory, RefusesImpossibleMissions) {
  using ::testing::HasSubstr;
  try {
    MissionTrajectory(loop(), 1.49, TakeoffSettings{}, std::nullopt);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("takeoff"));
  }
  CircleSettings endless;
  endless.center_m = Vec3(0, 0, 1);
  try {
    MissionTrajectory(std::make_shared<CircleTrajectory>(endless), 0.0, std::nullopt,
                      LandingSettings{});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("never ends"));
  }
  LandingSettings fast;
  fast.speed_mps = 3.0;
  EXPECT_THROW(MissionTrajectory(std::make_shared<HoverTrajectory>(Vec3(0, 0, 1), 0.0), 0.0,
                                 std::nullopt, fast),
               ConfigError);
}

}  // namespace
}  // namespace mavmpc
