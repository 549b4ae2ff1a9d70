#pragma once
/// \file Heading control shared by the outer-loop controllers: the paper's controllers command the
/// yaw rate directly (eq. 5c assumes it is tracked instantly), so a proportional law on the wrapped
/// yaw error plus the reference yaw rate as feed-forward is enough.

#include <string>

namespace mavmpc {

/// Gains and limits of the yaw-rate law.
struct YawControllerSettings {
  double yaw_gain_per_s = 2.0;     ///< yaw rate per rad of wrapped yaw error [1/s], >= 0
  double rate_limit_radps = 1.57;  ///< |psi_dot_cmd| limit [rad/s], > 0 (vehicle limit)
  bool use_feedforward = true;     ///< add the reference yaw rate

  /// Throws ConfigError naming the field, its value and the allowed range.
  void validate(const std::string& where = "yaw_controller") const;
};

/// psi_dot_cmd = clamp(ff + gain * wrap(psi_ref - psi), -limit, limit).
class YawController {
 public:
  /// Throws ConfigError on invalid settings.
  explicit YawController(const YawControllerSettings& settings);

  /// Yaw-rate command [rad/s]; sets *saturated (if given) when the clamp was active. Non-finite
  /// inputs give 0.
  double command(double yaw_rad, double yaw_ref_rad, double yaw_rate_ref_radps,
                 bool* saturated = nullptr) const noexcept;

  const YawControllerSettings& settings() const { return settings_; }

 private:
  YawControllerSettings settings_;
};

}  // namespace mavmpc
