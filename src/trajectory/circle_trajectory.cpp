#include "mavmpc/trajectory/circle_trajectory.hpp"

#include <cmath>

#include "mavmpc/core/config_error.hpp"
#include "trajectory/curve_motion.hpp"
#include "trajectory/trajectory_ranges.hpp"

namespace mavmpc {

void CircleSettings::validate(const std::string& where) const {
  require_each_in_range(where, "center_m", center_m, detail::trajectory_position_range());
  detail::validate_curve_motion(where, "radius_m", radius_m, speed_mps, ramp_time_s, duration_s);
  require_angle_in_range_deg(where, "start_angle_deg", start_angle_rad,
                             detail::trajectory_angle_range_deg());
  require_angle_in_range_deg(where, "yaw_deg", yaw_rad, detail::trajectory_angle_range_deg());
}

CircleTrajectory::CircleTrajectory(const CircleSettings& settings) : settings_(settings) {
  settings_.validate();
}

ReferencePoint CircleTrajectory::sample(double t) const {
  const CircleSettings& s = settings_;
  const detail::PhaseProfile profile{s.speed_mps / s.radius_m, s.ramp_time_s, s.duration_s};
  const double dir = s.clockwise ? -1.0 : 1.0;
  const detail::Jet theta = profile.eval(t);
  const detail::Jet phi = dir * theta + s.start_angle_rad;
  const detail::Jet cx = detail::cos(phi);
  const detail::Jet sy = detail::sin(phi);

  ReferencePoint p;
  p.time_s = t;
  p.position_m = s.center_m + s.radius_m * Vec3(cx.v, sy.v, 0.0);
  p.velocity_mps = s.radius_m * Vec3(cx.d, sy.d, 0.0);
  p.acceleration_mps2 = s.radius_m * Vec3(cx.dd, sy.dd, 0.0);
  switch (s.yaw_mode) {
    case YawMode::kFixed:
      p.yaw_rad = wrap_angle(s.yaw_rad);
      break;
    case YawMode::kTangent:  // the direction of travel is phi +/- 90 deg even at rest
      p.yaw_rad = wrap_angle(phi.v + dir * 0.5 * kPi);
      p.yaw_rate_radps = phi.d;
      break;
    case YawMode::kCenter:
      p.yaw_rad = wrap_angle(phi.v + kPi);
      p.yaw_rate_radps = phi.d;
      break;
  }
  return p;
}

}  // namespace mavmpc
