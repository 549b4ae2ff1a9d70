#include "mavmpc/trajectory/step_trajectory.hpp"

#include <cmath>

#include "mavmpc/core/config_error.hpp"

namespace mavmpc {

StepTrajectory::StepTrajectory(const Vec3& start_m, double start_yaw_rad, const Vec3& amplitude_m,
                               double step_time_s, double yaw_step_rad)
    : start_m_(start_m),
      start_yaw_rad_(start_yaw_rad),
      amplitude_m_(amplitude_m),
      step_time_s_(step_time_s),
      yaw_step_rad_(yaw_step_rad) {
  if (!start_m.allFinite() || !amplitude_m.allFinite() || !std::isfinite(start_yaw_rad) ||
      !std::isfinite(yaw_step_rad)) {
    throw ConfigError("step trajectory: start, amplitude and yaw values must be finite");
  }
  require_in_range("step trajectory", "step_time_s", step_time_s, Range::non_negative());
}

ReferencePoint StepTrajectory::sample(double t) const {
  ReferencePoint p;
  p.time_s = t;
  if (t >= step_time_s_) {
    p.position_m = start_m_ + amplitude_m_;
    p.yaw_rad = wrap_angle(start_yaw_rad_ + yaw_step_rad_);
  } else {  // also NaN
    p.position_m = start_m_;
    p.yaw_rad = wrap_angle(start_yaw_rad_);
  }
  return p;
}

}  // namespace mavmpc
