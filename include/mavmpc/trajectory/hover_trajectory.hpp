#pragma once
/// \file A constant set point.

#include "mavmpc/trajectory/trajectory.hpp"

namespace mavmpc {

/// Holds one position and yaw forever (zero velocity, acceleration and yaw rate).
class HoverTrajectory : public Trajectory {
 public:
  /// Throws ConfigError for a position beyond 1e6 m or a yaw beyond 3600 deg either way (NaN and
  /// infinity included).
  HoverTrajectory(const Vec3& position_m, double yaw_rad);
  ReferencePoint sample(double t) const override;
  /// The set point never moves: 0.
  double duration_s() const override { return 0.0; }

 private:
  Vec3 position_m_;
  double yaw_rad_;
};

}  // namespace mavmpc
