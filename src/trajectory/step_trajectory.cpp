#include "mavmpc/trajectory/step_trajectory.hpp"

#include <cmath>

#include "mavmpc/core/config_error.hpp"
#include "trajectory/trajectory_ranges.hpp"

namespace mavmpc {

StepTrajectory::StepTrajectory(const Vec3& start_m, double start_yaw_rad, const Vec3& amplitude_m,
                               double step_time_s, double yaw_step_rad)
    : start_m_(start_m),
      start_yaw_rad_(start_yaw_rad),
      amplitude_m_(amplitude_m),
      step_time_s_(step_time_s),
      yaw_step_rad_(yaw_step_rad) {
  // Named by the keys of the trajectory file (`type: step`).
  const std::string where = "step trajectory";
  require_each_in_range(where, "position_m", start_m, detail::trajectory_position_range());
  require_angle_in_range_deg(where, "yaw_deg", start_yaw_rad, detail::trajectory_angle_range_deg());
  require_each_in_range(where, "amplitude_m", amplitude_m, detail::trajectory_position_range());
  require_in_range(where, "step_time_s", step_time_s, detail::trajectory_time_range());
  require_angle_in_range_deg(where, "yaw_step_deg", yaw_step_rad,
                             detail::trajectory_angle_range_deg());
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
