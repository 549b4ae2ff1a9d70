#pragma once
/// \file Settings of the fixed-step plant integration (shared by both plants).

#include <string>

namespace mavmpc {

/// Integration settings of MultirotorSim and AttitudeLoopPlant.
struct SimSettings {
  /// Fixed RK4 step rate [Hz], in [10, 100000]. The attitude controller rate
  /// (vehicle.attitude_controller.rate_hz) must divide it. YAML key `rate_hz`.
  double rate_hz = 1000.0;

  /// Integration step 1 / rate_hz [s].
  double step_s() const { return 1.0 / rate_hz; }
  /// Throws ConfigError naming the field, value and allowed range.
  void validate(const std::string& where = "sim") const;
};

}  // namespace mavmpc
