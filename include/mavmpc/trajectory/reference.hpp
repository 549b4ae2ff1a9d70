#pragma once
/// \file Reference points and horizons: what trajectories give and controllers read.

#include <vector>

#include "mavmpc/core/types.hpp"

namespace mavmpc {

/// The desired flat output and its derivatives at one instant (world frame).
struct ReferencePoint {
  double time_s = 0.0;
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps = Vec3::Zero();
  Vec3 acceleration_mps2 = Vec3::Zero();
  double yaw_rad = 0.0;  ///< wrapped to (-pi, pi]
  double yaw_rate_radps = 0.0;
};

/// The reference over a prediction horizon: points[k] is the reference at t0 + k dt_s,
/// k = 0..N (N + 1 points). Sized once by the owner; filling it does not allocate.
struct ReferenceHorizon {
  double dt_s = 0.1;
  std::vector<ReferencePoint> points;

  ReferenceHorizon() = default;
  ReferenceHorizon(int steps, double dt) : dt_s(dt), points(static_cast<std::size_t>(steps) + 1) {}
  int steps() const { return static_cast<int>(points.size()) - 1; }
  const ReferencePoint& now() const { return points.front(); }
};

}  // namespace mavmpc
