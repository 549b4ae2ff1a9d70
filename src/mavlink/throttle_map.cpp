#include "mavmpc/mavlink/throttle_map.hpp"

#include <algorithm>
#include <cmath>

#include "mavmpc/core/config_error.hpp"

namespace mavmpc {

ThrottleMap::ThrottleMap(const ThrottleMapSettings& settings, double hover_thrust_n)
    : factor_(settings.thrust_model_factor) {
  settings.validate("throttle map");
  if (!(hover_thrust_n > 0.0) || !std::isfinite(hover_thrust_n)) {
    throw ConfigError("throttle map: hover thrust " + std::to_string(hover_thrust_n) +
                      " N: must be positive and finite");
  }
  const double u = settings.hover_throttle;
  full_thrust_n_ = hover_thrust_n / (factor_ * u * u + (1.0 - factor_) * u);
}

double ThrottleMap::throttle_from_thrust(double thrust_n) const {
  if (!std::isfinite(thrust_n)) return 0.0;
  const double r = std::clamp(thrust_n / full_thrust_n_, 0.0, 1.0);
  if (factor_ < 1e-9) return r;
  // Positive root of f u^2 + (1 - f) u - r = 0.
  const double b = 1.0 - factor_;
  const double u = (-b + std::sqrt(b * b + 4.0 * factor_ * r)) / (2.0 * factor_);
  return std::clamp(u, 0.0, 1.0);
}

double ThrottleMap::thrust_from_throttle(double throttle) const {
  const double u = std::isfinite(throttle) ? std::clamp(throttle, 0.0, 1.0) : 0.0;
  return full_thrust_n_ * (factor_ * u * u + (1.0 - factor_) * u);
}

}  // namespace mavmpc
