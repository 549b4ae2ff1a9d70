#include "mavmpc/trajectory/hover_trajectory.hpp"

#include <cmath>

#include "mavmpc/core/config_error.hpp"
#include "trajectory/trajectory_ranges.hpp"

namespace mavmpc {

HoverTrajectory::HoverTrajectory(const Vec3& position_m, double yaw_rad)
    : position_m_(position_m), yaw_rad_(wrap_angle(yaw_rad)) {
  const std::string where = "hover trajectory";
  require_each_in_range(where, "position_m", position_m, detail::trajectory_position_range());
  require_angle_in_range_deg(where, "yaw_deg", yaw_rad, detail::trajectory_angle_range_deg());
}

ReferencePoint HoverTrajectory::sample(double t) const {
  ReferencePoint p;
  p.time_s = t;
  p.position_m = position_m_;
  p.yaw_rad = yaw_rad_;
  return p;
}

}  // namespace mavmpc
