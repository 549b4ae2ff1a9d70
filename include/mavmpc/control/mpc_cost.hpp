#pragma once
/// \file The cost both model predictive controllers minimise (paper eq. 7 and 13): horizon, step,
/// the diagonal weights Q_x, R_u and R_delta, and the gain of the yaw law that closes the heading
/// outside the MPC. LinearMpcSettings and NonlinearMpcSettings both are an MpcCostSettings, so
/// "the two MPCs minimise the same cost" (the paper's comparison) is a fact of the types: a
/// scenario gives the NMPC the linear MPC's MpcCostSettings (nonlinear_mpc_settings_from()).

#include <Eigen/Core>
#include <string>

#include "mavmpc/core/types.hpp"

namespace mavmpc {

/// The input reference u_ref,k that R_u pulls the plan toward (eq. 7, 13).
enum class InputReference {
  /// The paper's: eq. (5)'s steady state phi_cmd = phi_ref / k_phi at each node, as if the
  /// attitude loop had no lag. On a turning tilt it asks for a command that lags the one the
  /// plan needs, and the R_u pull toward it biases the tracking (docs/lmpc.md).
  kSteadyState,
  /// The command sequence along which the discretised eq. (5) passes exactly through the
  /// reference tilts: phi_cmd,k = (phi_ref,k+1 - a phi_ref,k) / ((1 - a) k_phi), a = e^(-dt/tau),
  /// so (x_ref, u_ref) is a trajectory of the attitude model, not only an equilibrium per node.
  kTrajectory,
};

/// Horizon, weights and yaw gain of an MPC. Flat, with units; validate() names the offending
/// field. Defaults follow the open-source release of the paper's controller (mav_control_rw
/// linear MPC: positions 40/40/60, velocities 20/20/25, attitude 20/20, commands 35/35/2) with
/// the command weights lowered to 25/25/1 for a quicker response (see LinearMpcSettings).
struct MpcCostSettings {
  int horizon_steps = 20;  ///< N, prediction steps / shooting intervals [-], in [1, 200]
  double dt_s = 0.1;       ///< prediction step [s], in (0, 1]; the controller may run faster
  Vec3 q_position = Vec3(40.0, 40.0, 60.0);  ///< Q_x diagonal on p [1/m^2], >= 0
  Vec3 q_velocity = Vec3(20.0, 20.0, 25.0);  ///< Q_x diagonal on v [s^2/m^2], >= 0
  /// Q_x on the heading-free attitude (phi_I, theta_I) of eq. (6) [1/rad^2], >= 0. The NMPC
  /// rotates it into the body roll/pitch at the predicted yaw. Yaw itself is not penalised (the
  /// yaw law below closes it).
  Eigen::Vector2d q_attitude = Eigen::Vector2d(20.0, 20.0);
  /// R_u diagonal on (phi_cmd, theta_cmd, T_cmd) [1/rad^2, 1/rad^2, s^4/m^2], > 0.
  Vec3 r_command = Vec3(25.0, 25.0, 1.0);
  /// Optional weight on u_k - u_k-1 (per prediction step, u_-1 = last applied input), >= 0.
  Vec3 r_delta_command = Vec3(0.0, 0.0, 0.0);
  double yaw_gain_per_s = 2.0;  ///< P gain of the yaw-rate law [1/s], in [0, 100]
  InputReference input_reference = InputReference::kSteadyState;  ///< the paper's by default

  /// Throws ConfigError "<where>: '<field>' = <value>: must be <range>".
  void validate(const std::string& where) const;
};

}  // namespace mavmpc
