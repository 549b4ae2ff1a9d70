#pragma once
/// \file Touchdown detection from the state estimate, as an autopilot's land detector does it:
/// during a landing the reference keeps descending below the vehicle, and a vehicle that has
/// stopped following it has met the ground.

#include <string>

#include "mavmpc/core/types.hpp"

namespace mavmpc {

/// YAML `landing_detector:` of a scenario.
struct LandDetectorSettings {
  double max_vertical_speed_mps = 0.1;  ///< |v_z| below this counts as stopped [m/s], > 0
  double min_reference_below_m = 0.1;   ///< the reference is at least this below the vehicle [m]
  double hold_s = 0.3;                  ///< both for this long means landed [s], in (0, 10]

  void validate(const std::string& where = "landing_detector") const;
};

/// Feed it every tick while landing; once it reports landed the runner cuts the thrust to idle.
/// update() never allocates or throws.
class LandDetector {
 public:
  explicit LandDetector(const LandDetectorSettings& settings);
  /// estimate: the state the controller sees; reference_z_m: the reference height now; dt_s: the
  /// tick. Returns true from the tick the conditions have held for hold_s on.
  bool update(const VehicleState& estimate, double reference_z_m, double dt_s) noexcept;
  void reset() noexcept;
  bool landed() const { return landed_; }

 private:
  LandDetectorSettings settings_;
  double held_s_ = 0.0;
  bool landed_ = false;
};

}  // namespace mavmpc
