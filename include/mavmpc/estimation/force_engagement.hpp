#pragma once
/// \file Kick-free engagement: the observer's F_ext estimate reaches the controllers through a
/// ramp that starts at zero when the controller engages.

#include <string>

#include "mavmpc/core/types.hpp"

namespace mavmpc {

/// YAML `observer: engagement_ramp_s:`.
struct ForceEngagementSettings {
  /// Time over which the estimate is blended in from zero [s], in [0, 10]; 0 passes it through.
  /// Why: in its first updates the EKF's force estimate is mostly differentiated velocity noise
  /// (its prior is wide, initial_force_std_n 5 N, so a disturbance present at the start is
  /// found quickly). With 0.01 m/s velocity noise at 100 Hz that is several newtons within
  /// 30 ms (3.7 N on the NEO), and a controller acting on it lurches by 15 degrees. Over 1 s the
  /// estimate's own error falls by more than 10x, so the product (weight x error) stays small
  /// throughout; the observer itself is untouched.
  double ramp_s = 1.0;

  void validate(const std::string& where = "observer") const;
};

/// F_used = w(t) F_est with w rising smoothly (w = s^2 (3 - 2 s), s = t / ramp) from 0 to 1.
/// apply() never allocates or throws.
class ForceEngagementRamp {
 public:
  explicit ForceEngagementRamp(const ForceEngagementSettings& settings);
  /// Advances the ramp by dt_s and returns the weighted force.
  Vec3 apply(const Vec3& force_n, double dt_s) noexcept;
  /// Restarts the ramp at zero (a new engagement).
  void reset() noexcept { elapsed_s_ = 0.0; }
  double weight() const noexcept;

 private:
  ForceEngagementSettings settings_;
  double elapsed_s_ = 0.0;
};

}  // namespace mavmpc
