#pragma once
/// \file The vehicle's own low-level attitude controller (the simulated autopilot): roll/pitch
/// attitude P loop -> body-rate P(+D) loop -> inverse allocation with saturation handling.

#include "mavmpc/core/types.hpp"
#include "mavmpc/model/allocation.hpp"
#include "mavmpc/model/vehicle_params.hpp"

namespace mavmpc {

/// Cascaded attitude controller running at vehicle.attitude_controller.rate_hz.
///
///  1. Euler-rate desires: phi_dot_des = roll_p (roll_command_scale phi_cmd - phi),
///     theta_dot_des = pitch_p (pitch_command_scale theta_cmd - theta), psi_dot_des = psi_dot_cmd;
///     mapped to body rates with the ZYX kinematics omega = W(phi, theta) [phi_dot theta_dot
///     psi_dot]^T.
///  2. Rate loop: alpha = rate_p .* (omega_des - omega) - rate_d omega_dot_measured,
///     tau_des = J alpha + omega x J omega (cancels the gyroscopic term of eq. 3d).
///  3. Collective thrust clamped to [0, max rotor thrust]; n^2 = A^+ [T; tau] (eq. 3d inverted),
///     then saturation handling: yaw torque is reduced first; if the thrust and roll/pitch torque
///     still do not fit in [n_min^2, n_max^2], the thrust is shifted, and if the roll/pitch
///     torque alone does not fit, it is scaled down; finally every n^2 is clamped.
///
/// Never allocates or throws after construction.
class AttitudeController {
 public:
  /// Throws ConfigError if the allocation cannot be built.
  explicit AttitudeController(const VehicleParams& vehicle);

  /// Forgets the rate history (for the derivative term).
  void reset();
  /// One controller tick. attitude and body rate are the true ones (the autopilot's own
  /// estimator is assumed perfect). Writes commanded rotor speeds [rad/s] (size N_r) and returns
  /// true if any saturation handling changed the allocation. A non-finite command is replaced by
  /// level attitude, zero yaw rate and hover thrust.
  bool update(const AttitudeCommand& command, const Quat& attitude, const Vec3& body_rate_radps,
              RotorVector* rotor_speed_command_radps);

  /// Allocates a body wrench to rotor speeds with the saturation handling of step 3. Returns true
  /// if it saturated.
  bool allocate(const Wrench& wrench, RotorVector* rotor_speed_command_radps) const;

  /// Rotor-failure handling: marks rotor i lost (or healthy again) and re-solves the allocation
  /// over the remaining rotors with thrust, roll and pitch ahead of yaw: the least-norm n^2 for
  /// [T; tau_x; tau_y] over the healthy rotors, plus a pure-yaw direction in the null space of
  /// those three rows that corrects the yaw torque as far as the rotor limits allow (on a
  /// hexacopter with one rotor lost the opposite rotor must stay near idle at hover, so yaw
  /// authority is partial; on a quadrotor there is none). A lost rotor is commanded to idle.
  /// Returns false (and changes nothing) for an invalid index or if the remaining rotors cannot
  /// produce thrust, roll and pitch torque independently. Not real-time: called on the event.
  bool set_rotor_lost(int rotor_index, bool lost);
  /// True while some rotor is marked lost.
  bool degraded() const { return degraded_; }

  double period_s() const { return period_s_; }
  const Allocation& allocation() const { return allocation_; }
  /// Desired body rate of the last tick [rad/s].
  const Vec3& desired_body_rate() const { return desired_body_rate_; }

 private:
  AttitudeControllerGains gains_;
  Mat3 inertia_;
  double mass_kg_;
  Allocation allocation_;
  double period_s_;
  double max_thrust_n_;
  double n_sq_min_;
  double n_sq_max_;
  // Degraded allocation (some rotor lost): columns T, tau_x, tau_y, pure yaw; see set_rotor_lost.
  bool degraded_ = false;
  RotorVector lost_;  // 1 for a lost rotor, else 0
  InverseAllocationMatrix degraded_inverse_;
  Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxRotors> yaw_row_;
  Vec3 previous_rate_ = Vec3::Zero();
  bool has_previous_rate_ = false;
  Vec3 desired_body_rate_ = Vec3::Zero();
};

}  // namespace mavmpc
