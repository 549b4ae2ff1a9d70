// The time-scaled trajectory of the aggressiveness sweep: the same path on a scaled clock, with
// derivatives that follow the chain rule (checked against finite differences of the position)
// and a peak acceleration that scales with the square of the speed.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/trajectory/circle_trajectory.hpp"
#include "mavmpc/trajectory/polynomial_trajectory.hpp"
#include "mavmpc/trajectory/time_scaled_trajectory.hpp"
#include "mavmpc/trajectory/trajectory_stats.hpp"

namespace mavmpc {
namespace {

std::shared_ptr<const Trajectory> loop() {
  std::vector<Waypoint> w(4);
  w[0].position_m = Vec3(0, 0, 1);
  w[0].yaw_rad = 0.0;
  w[1].position_m = Vec3(4, 2, 2);
  w[1].yaw_rad = 1.0;
  w[2].position_m = Vec3(0, 4, 1.5);
  w[2].yaw_rad = 0.5;
  w[3].position_m = Vec3(0, 0, 1);
  w[3].yaw_rad = 0.0;
  return std::make_shared<PolynomialTrajectory>(w, std::vector<double>{2.5, 2.3, 2.5});
}

TEST(TimeScaledTrajectory, SamePathOnAScaledClock) {
  const auto base = loop();
  for (double s : {0.5, 1.0, 1.7}) {
    const TimeScaledTrajectory f(base, s);
    EXPECT_DOUBLE_EQ(f.duration_s(), base->duration_s() / s);
    for (double t : {0.0, 0.7, 2.9, 4.4, 100.0}) {
      const ReferencePoint p = f.sample(t), q = base->sample(s * t);
      EXPECT_EQ(p.time_s, t);
      EXPECT_TRUE(p.position_m.isApprox(q.position_m, 1e-15)) << s << " " << t;
      EXPECT_DOUBLE_EQ(p.yaw_rad, q.yaw_rad);
    }
  }
}

TEST(TimeScaledTrajectory, DerivativesMatchFiniteDifferences) {
  const TimeScaledTrajectory f(loop(), 1.6);
  const double h = 1e-5;
  for (double t : {0.3, 1.1, 2.0, 3.7, 4.5}) {
    const ReferencePoint p = f.sample(t);
    const Vec3 v_fd = (f.sample(t + h).position_m - f.sample(t - h).position_m) / (2 * h);
    const Vec3 a_fd = (f.sample(t + h).velocity_mps - f.sample(t - h).velocity_mps) / (2 * h);
    const double r_fd = (f.sample(t + h).yaw_rad - f.sample(t - h).yaw_rad) / (2 * h);
    EXPECT_LT((p.velocity_mps - v_fd).norm(), 1e-6) << t;
    EXPECT_LT((p.acceleration_mps2 - a_fd).norm(), 1e-5) << t;
    EXPECT_NEAR(p.yaw_rate_radps, r_fd, 1e-6) << t;
  }
}

TEST(TimeScaledTrajectory, PeakAccelerationScalesWithTheSquareOfTheSpeed) {
  const auto base = loop();
  const TrajectoryPeaks b = trajectory_peaks(*base, base->duration_s(), 1e-4);
  for (double s : {0.6, 1.3, 2.0}) {
    const TimeScaledTrajectory f(base, s);
    const TrajectoryPeaks p = trajectory_peaks(f, f.duration_s(), 1e-4 / s);
    EXPECT_NEAR(p.max_acceleration_mps2, s * s * b.max_acceleration_mps2,
                1e-6 * b.max_acceleration_mps2);
    EXPECT_NEAR(p.max_speed_mps, s * b.max_speed_mps, 1e-6 * b.max_speed_mps);
  }
}

TEST(TimeScaledTrajectory, RejectsBadSpeedAndNoBase) {
  EXPECT_THROW(TimeScaledTrajectory(loop(), 0.0), ConfigError);
  EXPECT_THROW(TimeScaledTrajectory(loop(), -1.0), ConfigError);
  EXPECT_THROW(TimeScaledTrajectory(loop(), std::nan("")), ConfigError);
  EXPECT_THROW(TimeScaledTrajectory(loop(), std::numeric_limits<double>::infinity()), ConfigError);
  EXPECT_THROW(TimeScaledTrajectory(nullptr, 1.0), ConfigError);
}

}  // namespace
}  // namespace mavmpc
