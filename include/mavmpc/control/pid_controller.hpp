#pragma once
/// \file The cascaded baseline a stock autopilot flies: position P -> velocity PID ->
/// acceleration -> attitude and collective thrust. The comparison's "what you get without MPC".

#include <string>

#include "mavmpc/control/controller.hpp"
#include "mavmpc/control/yaw_controller.hpp"
#include "mavmpc/model/vehicle_params.hpp"

namespace mavmpc {

/// Gains of the cascaded baseline, tuned on the NEO (see docs/pid.md for how).
struct PidSettings {
  Vec3 position_p = Vec3(1.1, 1.1, 1.5);    ///< desired velocity per m of position error [1/s]
  Vec3 velocity_p = Vec3(3.2, 3.2, 3.0);    ///< desired acceleration per m/s of error [1/s]
  Vec3 velocity_i = Vec3(0.8, 0.8, 1.0);    ///< integral gain on velocity error [1/s^2]
  Vec3 velocity_d = Vec3(0.05, 0.05, 0.0);  ///< derivative gain on measured acceleration [-]
  Vec3 integral_limit_mps2 = Vec3(3.0, 3.0, 3.0);  ///< anti-windup clamp of the I term [m/s^2]
  double max_horizontal_speed_mps = 6.0;           ///< limit on the position loop's velocity demand
  double max_vertical_speed_mps = 3.0;             ///< same, vertical [m/s]
  double tilt_max_rad = kPi / 4;  ///< tilt limit [rad] (45 deg; vehicle limits also apply)
  double yaw_gain_per_s = 1.5;    ///< yaw-rate per rad of wrapped yaw error [1/s]
  bool use_feedforward = true;    ///< add the reference velocity and acceleration

  /// Throws ConfigError naming the field, the value and the allowed range.
  void validate(const std::string& where = "pid") const;
};

/// The cascaded PID baseline. update() allocates nothing and never throws.
class PidController : public Controller {
 public:
  PidController(const VehicleParams& vehicle, const PidSettings& settings);

  std::string name() const override { return "pid"; }
  int horizon_steps() const override { return 0; }  // needs only the current reference point
  double horizon_dt_s() const override { return 0.1; }
  ControllerOutput update(const ControllerInput& input) noexcept override;
  void reset() noexcept override;

  /// The velocity-loop integrator [m/s^2] (for tests).
  const Vec3& integral() const { return integral_; }

 private:
  VehicleParams vehicle_;
  PidSettings settings_;
  YawController yaw_;
  Vec3 integral_ = Vec3::Zero();
  Vec3 previous_velocity_ = Vec3::Zero();
  Vec3 filtered_acceleration_ = Vec3::Zero();
  double previous_time_s_ = 0.0;
  bool has_previous_ = false;
};

}  // namespace mavmpc
