#pragma once
/// \file A step of the set point, for step-response experiments (paper §7, Fig. "steps").

#include "mavmpc/trajectory/trajectory.hpp"

namespace mavmpc {

/// Holds start_m and start_yaw_rad until step_time_s, then start_m + amplitude_m and
/// start_yaw_rad + yaw_step_rad. The reference is a true step: velocity, acceleration and yaw
/// rate are zero everywhere (the derivative at the jump is an impulse the reference does not
/// carry), so a controller sees only the position error.
class StepTrajectory : public Trajectory {
 public:
  /// Throws ConfigError for a position or amplitude beyond 1e6 m, a yaw or yaw step beyond
  /// 3600 deg either way, or step_time_s outside [0, 1e6] s (NaN and infinity included).
  StepTrajectory(const Vec3& start_m, double start_yaw_rad, const Vec3& amplitude_m,
                 double step_time_s, double yaw_step_rad = 0.0);
  /// The start values for t < step_time_s, the stepped values from step_time_s on.
  ReferencePoint sample(double t) const override;
  double duration_s() const override { return step_time_s_; }

  double step_time_s() const { return step_time_s_; }
  const Vec3& start_m() const { return start_m_; }
  const Vec3& amplitude_m() const { return amplitude_m_; }

 private:
  Vec3 start_m_;
  double start_yaw_rad_;
  Vec3 amplitude_m_;
  double step_time_s_;
  double yaw_step_rad_;
};

}  // namespace mavmpc
