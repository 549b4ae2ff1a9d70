#pragma once
/// \file Collective thrust [N] <-> normalised throttle [0, 1], the unit of SET_ATTITUDE_TARGET's
/// `thrust` field. PX4's thrust model (parameter THR_MDL_FAC, mc_att_control):
///   T / T_full = f u^2 + (1 - f) u,   u in [0, 1],  f = thrust_model_factor in [0, 1],
/// with T_full the thrust at full throttle, fixed here by the measured hover throttle u_h:
/// T_full = m g / (f u_h^2 + (1 - f) u_h). f = 0 is linear (ArduPilot's MOT_THST_EXPO = 0).
/// The map's residual error is a force the disturbance observer absorbs.

#include "mavmpc/model/vehicle_params.hpp"

namespace mavmpc {

class ThrottleMap {
 public:
  /// Throws ConfigError for invalid settings or a non-positive hover thrust.
  ThrottleMap(const ThrottleMapSettings& settings, double hover_thrust_n);
  /// Throttle for a thrust, clamped to [0, 1]; NaN gives 0.
  double throttle_from_thrust(double thrust_n) const;
  /// Thrust for a throttle (clamped to [0, 1] first; NaN gives 0).
  double thrust_from_throttle(double throttle) const;
  double full_thrust_n() const { return full_thrust_n_; }

 private:
  double factor_;
  double full_thrust_n_;
};

}  // namespace mavmpc
