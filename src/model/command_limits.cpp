#include "mavmpc/model/command_limits.hpp"

#include <algorithm>
#include <cmath>

namespace mavmpc {

AttitudeCommand hover_command(const VehicleParams& vehicle) noexcept {
  AttitudeCommand c;  // level, no yaw rate
  c.thrust_n = std::clamp(vehicle.hover_thrust_n(), vehicle.limits.thrust_min_n,
                          vehicle.limits.thrust_max_n);
  return c;
}

bool within_limits(const AttitudeCommand& c, const CommandLimits& l) noexcept {
  const double eps = kCommandLimitTolerance;
  return is_finite(c) && std::abs(c.roll_rad) <= l.roll_max_rad + eps &&
         std::abs(c.pitch_rad) <= l.pitch_max_rad + eps &&
         std::abs(c.yaw_rate_radps) <= l.yaw_rate_max_radps + eps &&
         c.thrust_n >= l.thrust_min_n - eps && c.thrust_n <= l.thrust_max_n + eps;
}

AttitudeCommand clamp_to_limits(const AttitudeCommand& c, const CommandLimits& l) noexcept {
  AttitudeCommand out;
  out.roll_rad = std::clamp(c.roll_rad, -l.roll_max_rad, l.roll_max_rad);
  out.pitch_rad = std::clamp(c.pitch_rad, -l.pitch_max_rad, l.pitch_max_rad);
  out.yaw_rate_radps = std::clamp(c.yaw_rate_radps, -l.yaw_rate_max_radps, l.yaw_rate_max_radps);
  out.thrust_n = std::clamp(c.thrust_n, l.thrust_min_n, l.thrust_max_n);
  return out;
}

double tilt_compensated_thrust_n(double vertical_thrust_n, double roll_rad, double pitch_rad,
                                 const CommandLimits& l) noexcept {
  const double r = std::clamp(roll_rad, -l.roll_max_rad, l.roll_max_rad);
  const double p = std::clamp(pitch_rad, -l.pitch_max_rad, l.pitch_max_rad);
  return vertical_thrust_n / (std::cos(r) * std::cos(p));
}

}  // namespace mavmpc
