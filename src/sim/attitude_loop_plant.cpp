#include "mavmpc/sim/attitude_loop_plant.hpp"

#include <algorithm>
#include <cmath>

namespace mavmpc {

AttitudeLoopPlant::AttitudeLoopPlant(const VehicleParams& vehicle, const SimSettings& settings,
                                     const WindSettings& wind, std::uint64_t seed)
    : dynamics_((vehicle.validate(vehicle.name), vehicle)),
      mass_kg_(vehicle.mass_kg),
      max_thrust_n_(vehicle.max_rotor_thrust_n()),
      seed_(seed),
      step_s_((settings.validate(), settings.step_s())),
      wind_(wind, seed) {
  reset(VehicleState{});
}

void AttitudeLoopPlant::reset(const VehicleState& initial) {
  start_time_s_ = initial.time_s;
  time_s_ = initial.time_s;
  step_count_ = 0;
  const EulerAngles e = euler_from_quaternion(initial.attitude);
  x_.segment<3>(Dynamics::kPosition) = initial.position_m;
  x_.segment<3>(Dynamics::kVelocity) = initial.velocity_mps;
  x_(Dynamics::kRoll) = e.roll_rad;
  x_(Dynamics::kPitch) = e.pitch_rad;
  x_(Dynamics::kYaw) = e.yaw_rad;
  u_ << 0.0, 0.0, kGravity;  // level hover: T = g
  yaw_rate_radps_ = 0.0;
  wind_.reset(seed_, initial.time_s);
}

void AttitudeLoopPlant::set_command(const AttitudeCommand& command) {
  if (!is_finite(command)) return;
  u_(Dynamics::kRollCommand) = command.roll_rad;
  u_(Dynamics::kPitchCommand) = command.pitch_rad;
  u_(Dynamics::kThrust) = std::clamp(command.thrust_n, 0.0, max_thrust_n_) / mass_kg_;
  yaw_rate_radps_ = command.yaw_rate_radps;
}

void AttitudeLoopPlant::step() {
  // Parameters held over the step: yaw rate, wind, external force (eq. 3b, 5c).
  dynamics_.set_yaw_rate(yaw_rate_radps_);
  dynamics_.set_wind_velocity(wind_.velocity());
  dynamics_.set_external_acceleration(external_force_n_ / mass_kg_);
  const double h = step_s_;
  const Dynamics::State k1 = dynamics_.derivative(x_, u_);
  const Dynamics::State k2 = dynamics_.derivative(x_ + 0.5 * h * k1, u_);
  const Dynamics::State k3 = dynamics_.derivative(x_ + 0.5 * h * k2, u_);
  const Dynamics::State k4 = dynamics_.derivative(x_ + h * k3, u_);
  x_ += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  x_(Dynamics::kYaw) = wrap_angle(x_(Dynamics::kYaw));
  ++step_count_;
  time_s_ = start_time_s_ + static_cast<double>(step_count_) * step_s_;
  wind_.advance(h);
}

VehicleState AttitudeLoopPlant::state() const {
  VehicleState s;
  s.time_s = time_s_;
  s.position_m = x_.segment<3>(Dynamics::kPosition);
  s.velocity_mps = x_.segment<3>(Dynamics::kVelocity);
  const double phi = x_(Dynamics::kRoll), theta = x_(Dynamics::kPitch);
  s.attitude = quaternion_from_euler({phi, theta, x_(Dynamics::kYaw)});
  const Dynamics::Parameters& p = dynamics_.parameters();
  const double phi_dot = (p.roll_gain * u_(Dynamics::kRollCommand) - phi) / p.roll_time_constant_s;
  const double theta_dot =
      (p.pitch_gain * u_(Dynamics::kPitchCommand) - theta) / p.pitch_time_constant_s;
  const double psi_dot = yaw_rate_radps_;
  // ZYX Euler rates -> body rates.
  const double sp = std::sin(phi), cp = std::cos(phi), st = std::sin(theta), ct = std::cos(theta);
  s.body_rate_radps = Vec3(phi_dot - st * psi_dot, cp * theta_dot + sp * ct * psi_dot,
                           -sp * theta_dot + cp * ct * psi_dot);
  return s;
}

}  // namespace mavmpc
