#include "mavmpc/control/yaw_controller.hpp"

#include <algorithm>
#include <cmath>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/core/types.hpp"

namespace mavmpc {

void YawControllerSettings::validate(const std::string& where) const {
  require_in_range(where, "yaw_gain_per_s", yaw_gain_per_s, Range::closed(0.0, 100.0));
  require_in_range(where, "rate_limit_radps", rate_limit_radps, Range::open_closed(0.0, 100.0));
}

YawController::YawController(const YawControllerSettings& settings) : settings_(settings) {
  settings_.validate();
}

double YawController::command(double yaw_rad, double yaw_ref_rad, double yaw_rate_ref_radps,
                              bool* saturated) const noexcept {
  if (saturated != nullptr) *saturated = false;
  const double ff = settings_.use_feedforward ? yaw_rate_ref_radps : 0.0;
  const double raw = ff + settings_.yaw_gain_per_s * wrap_angle(yaw_ref_rad - yaw_rad);
  if (!std::isfinite(raw)) return 0.0;
  const double limit = settings_.rate_limit_radps;
  const double out = std::clamp(raw, -limit, limit);
  if (saturated != nullptr) *saturated = out != raw;
  return out;
}

}  // namespace mavmpc
