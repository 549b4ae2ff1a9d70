#include "mavmpc/trajectory/hover_trajectory.hpp"

#include <cmath>

#include "mavmpc/core/config_error.hpp"

namespace mavmpc {

HoverTrajectory::HoverTrajectory(const Vec3& position_m, double yaw_rad)
    : position_m_(position_m), yaw_rad_(wrap_angle(yaw_rad)) {
  if (!position_m.allFinite() || !std::isfinite(yaw_rad)) {
    throw ConfigError("hover trajectory: position and yaw must be finite");
  }
}

ReferencePoint HoverTrajectory::sample(double t) const {
  ReferencePoint p;
  p.time_s = t;
  p.position_m = position_m_;
  p.yaw_rad = yaw_rad_;
  return p;
}

}  // namespace mavmpc
