#pragma once
// Shared checks for every trajectory type: analytic derivatives against central finite
// differences, and the behaviour before the start and after the end.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "mavmpc/trajectory/trajectory.hpp"

namespace mavmpc::test {

/// Compares velocity, acceleration and yaw rate with central differences (step h) of position,
/// velocity and yaw at n times evenly spread in [t0, t1]; skip(t) excludes points near
/// intentional discontinuities. Tolerance: tol * (1 + |analytic|).
inline void expect_derivatives_match(const Trajectory& traj, double t0, double t1, int n,
                                     double tol = 1e-5,
                                     const std::function<bool(double)>& skip = nullptr) {
  const double h = 1e-4;
  int checked = 0;
  for (int i = 0; i < n; ++i) {
    const double t = t0 + (t1 - t0) * (i + 0.5) / n;
    if (skip && skip(t)) continue;
    const ReferencePoint p = traj.sample(t);
    const ReferencePoint pp = traj.sample(t + h);
    const ReferencePoint pm = traj.sample(t - h);
    const Vec3 fd_v = (pp.position_m - pm.position_m) / (2.0 * h);
    const Vec3 fd_a = (pp.velocity_mps - pm.velocity_mps) / (2.0 * h);
    const double fd_yaw_rate = wrap_angle(pp.yaw_rad - pm.yaw_rad) / (2.0 * h);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(p.velocity_mps[k], fd_v[k], tol * (1.0 + std::abs(fd_v[k])))
          << "velocity axis " << k << " at t = " << t;
      EXPECT_NEAR(p.acceleration_mps2[k], fd_a[k], tol * (1.0 + std::abs(fd_a[k])))
          << "acceleration axis " << k << " at t = " << t;
    }
    EXPECT_NEAR(p.yaw_rate_radps, fd_yaw_rate, tol * (1.0 + std::abs(fd_yaw_rate)))
        << "yaw rate at t = " << t;
    EXPECT_GT(p.yaw_rad, -kPi);
    EXPECT_LE(p.yaw_rad, kPi);
    ++checked;
  }
  EXPECT_GT(checked, n / 2);
}

/// After the end: the final position and yaw, zero velocity, acceleration and yaw rate.
inline void expect_holds_after_end(const Trajectory& traj) {
  const double end = traj.duration_s();
  ASSERT_TRUE(std::isfinite(end));
  const ReferencePoint at_end = traj.sample(end);
  for (double t : {end + 1e-9, end + 0.5, end + 100.0}) {
    const ReferencePoint p = traj.sample(t);
    EXPECT_TRUE(p.position_m.isApprox(at_end.position_m, 1e-12) ||
                (p.position_m - at_end.position_m).norm() < 1e-12);
    EXPECT_NEAR(wrap_angle(p.yaw_rad - at_end.yaw_rad), 0.0, 1e-12);
    EXPECT_EQ(p.velocity_mps.norm(), 0.0);
    EXPECT_EQ(p.acceleration_mps2.norm(), 0.0);
    EXPECT_EQ(p.yaw_rate_radps, 0.0);
    EXPECT_DOUBLE_EQ(p.time_s, t);
  }
}

/// Before the start (t < 0, and NaN): the start point.
inline void expect_start_before_zero(const Trajectory& traj) {
  const ReferencePoint p0 = traj.sample(0.0);
  for (double t : {-1e-9, -1.0, -1e6, std::nan("")}) {
    const ReferencePoint p = traj.sample(t);
    EXPECT_LT((p.position_m - p0.position_m).norm(), 1e-12) << "t = " << t;
    EXPECT_NEAR(wrap_angle(p.yaw_rad - p0.yaw_rad), 0.0, 1e-12);
    EXPECT_TRUE(p.velocity_mps.allFinite());
    EXPECT_TRUE(p.acceleration_mps2.allFinite());
  }
}

}  // namespace mavmpc::test
