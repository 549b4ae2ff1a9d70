#pragma once
/// \file The attitude-loop model of eq. (3a), (3b) and (5) that the NMPC and the observer use:
/// translational dynamics driven by a first-order closed-loop roll/pitch response and a held yaw
/// rate, with analytic Jacobians.
///
/// (Named AttitudeLoopDynamics because AttitudeLoopModel is the Table 2 parameter block in
/// vehicle_params.hpp.)

#include <Eigen/Core>

#include "mavmpc/core/types.hpp"
#include "mavmpc/model/vehicle_params.hpp"

namespace mavmpc {

/// Continuous-time model x_dot = f(x, u).
///
/// State x (9) = (p [m], v [m/s], phi, theta, psi [rad]), world frame, ZYX Euler angles.
/// Input u (3) = (phi_cmd [rad], theta_cmd [rad], T [m/s^2]) where T is the MASS-NORMALISED
/// collective thrust (thrust in newtons divided by the mass).
///
/// With R = Rz(psi) Ry(theta) Rx(phi), K = diag(k_D, k_D, 0) and the air-relative velocity
/// v_rel = v - v_wind:
///   p_dot     = v                                                        eq. (3a)
///   v_dot     = R e_z T - T R K R^T v_rel + F_ext/m - g e_z              eq. (3b)
///   phi_dot   = (k_phi phi_cmd - phi) / tau_phi                         eq. (5a)
///   theta_dot = (k_theta theta_cmd - theta) / tau_theta                 eq. (5b)
///   psi_dot   = psi_dot_cmd (held parameter)                             eq. (5c)
/// The drag term is eq. (3b) with the rotor drag summed over the rotors: sum f_T,i = m T.
///
/// A small value type: copy it freely; every call is allocation-free.
class AttitudeLoopDynamics {
 public:
  static constexpr int kStateSize = 9;
  static constexpr int kInputSize = 3;
  // Indices into the state and input vectors (no magic numbers at call sites).
  static constexpr int kPosition = 0;      ///< p: x(0..2)
  static constexpr int kVelocity = 3;      ///< v: x(3..5)
  static constexpr int kRoll = 6;          ///< phi
  static constexpr int kPitch = 7;         ///< theta
  static constexpr int kYaw = 8;           ///< psi
  static constexpr int kRollCommand = 0;   ///< u(0) = phi_cmd [rad]
  static constexpr int kPitchCommand = 1;  ///< u(1) = theta_cmd [rad]
  static constexpr int kThrust = 2;        ///< u(2) = T [m/s^2], mass-normalised

  using State = Eigen::Matrix<double, kStateSize, 1>;
  using Input = Eigen::Matrix<double, kInputSize, 1>;
  using StateJacobian = Eigen::Matrix<double, kStateSize, kStateSize>;
  using InputJacobian = Eigen::Matrix<double, kStateSize, kInputSize>;

  /// Model parameters (defaults: the NEO of Table 2, no wind, no external force).
  struct Parameters {
    double roll_time_constant_s = 0.1901;            ///< tau_phi [s], > 0
    double pitch_time_constant_s = 0.1721;           ///< tau_theta [s], > 0
    double roll_gain = 0.91;                         ///< k_phi [-]
    double pitch_gain = 0.96;                        ///< k_theta [-]
    double rotor_drag_coefficient = 0.01;            ///< k_D [s/m], >= 0
    double yaw_rate_radps = 0.0;                     ///< held psi_dot_cmd [rad/s]
    Vec3 external_acceleration_mps2 = Vec3::Zero();  ///< F_ext / m, world frame [m/s^2]
    Vec3 wind_velocity_mps = Vec3::Zero();           ///< v_wind, world frame [m/s]
  };

  /// NEO defaults.
  AttitudeLoopDynamics() = default;
  explicit AttitudeLoopDynamics(const Parameters& parameters) : parameters_(parameters) {}
  /// Time constants and gains from vehicle.attitude_model, k_D from the vehicle.
  explicit AttitudeLoopDynamics(const VehicleParams& vehicle);

  const Parameters& parameters() const { return parameters_; }
  Parameters& parameters() { return parameters_; }
  void set_yaw_rate(double yaw_rate_radps) { parameters_.yaw_rate_radps = yaw_rate_radps; }
  void set_external_acceleration(const Vec3& a_mps2) {
    parameters_.external_acceleration_mps2 = a_mps2;
  }
  void set_wind_velocity(const Vec3& v_mps) { parameters_.wind_velocity_mps = v_mps; }

  /// f(x, u).
  State derivative(const State& x, const Input& u) const;
  /// f(x, u) and its analytic Jacobians df/dx (9x9) and df/du (9x3). Either pointer may be null.
  State derivative(const State& x, const Input& u, StateJacobian* dfdx, InputJacobian* dfdu) const;

  /// R = Rz(psi) Ry(theta) Rx(phi).
  static Mat3 rotation(double roll_rad, double pitch_rad, double yaw_rad);

 private:
  Parameters parameters_;
};

}  // namespace mavmpc
