#pragma once
/// \file Hover linearisation of the MAV with the first-order attitude loop (paper §4.1, eq. 6, 8),
/// its exact zero-order-hold discretisation, and a discrete algebraic Riccati equation solver.
///
/// State x = (p, v, phi_I, theta_I) (8), input u = (phi_I_cmd, theta_I_cmd, T_cmd) (3) where the
/// angles are heading-free (eq. 6: the body angles rotated by -yaw) and T_cmd is the
/// mass-normalised thrust deviation from hover [m/s^2]; disturbance d = F_ext [N] (3, world
/// frame). World z up and R = Rz Ry Rx give, for small angles,
///   p_dot = v,
///   v_dot = (g theta_I, -g phi_I, T_cmd) - k_D g (v_x, v_y, 0) + F_ext / m,
///   phi_I_dot = (k_phi phi_I_cmd - phi_I) / tau_phi,  theta_I_dot likewise (eq. 5).
/// The drag term is the lumped rotor drag f_T K_drag R' v of eq. (3b) at hover thrust f_T = m g.

#include <Eigen/Core>

#include "mavmpc/model/vehicle_params.hpp"

namespace mavmpc {

constexpr int kHoverStateSize = 8;        ///< nx of the hover model
constexpr int kHoverInputSize = 3;        ///< nu of the hover model
constexpr int kHoverDisturbanceSize = 3;  ///< F_ext

/// Named indices into the hover model's state and input vectors.
namespace hover_index {
constexpr int kPx = 0, kPy = 1, kPz = 2;    ///< position [m]
constexpr int kVx = 3, kVy = 4, kVz = 5;    ///< velocity [m/s]
constexpr int kRoll = 6, kPitch = 7;        ///< heading-free roll phi_I, pitch theta_I [rad]
constexpr int kRollCmd = 0, kPitchCmd = 1;  ///< heading-free attitude commands [rad]
constexpr int kThrust = 2;                  ///< T_cmd, thrust deviation from hover [m/s^2]
}  // namespace hover_index

using HoverStateVector = Eigen::Matrix<double, kHoverStateSize, 1>;
using HoverInputVector = Eigen::Matrix<double, kHoverInputSize, 1>;
using HoverStateMatrix = Eigen::Matrix<double, kHoverStateSize, kHoverStateSize>;
using HoverInputMatrix = Eigen::Matrix<double, kHoverStateSize, kHoverInputSize>;
using HoverDisturbanceMatrix = Eigen::Matrix<double, kHoverStateSize, kHoverDisturbanceSize>;

/// x_dot = a x + b u + b_d F_ext (continuous, dt_s = 0) or x+ = a x + b u + b_d F_ext (eq. 8).
struct HoverModel {
  HoverStateMatrix a = HoverStateMatrix::Zero();
  HoverInputMatrix b = HoverInputMatrix::Zero();
  HoverDisturbanceMatrix b_d = HoverDisturbanceMatrix::Zero();
  double dt_s = 0.0;  ///< 0 for the continuous model, the sampling step [s] otherwise
};

/// Continuous-time hover linearisation for a vehicle. Throws ConfigError if the mass or the
/// attitude time constants are not positive.
HoverModel hover_model_continuous(const VehicleParams& vehicle);

/// Exact zero-order-hold discretisation (input and disturbance held over the step) through the
/// matrix exponential of the augmented matrix [[A, B, B_d], [0, 0, 0]] dt. Throws ConfigError if
/// dt_s is not positive or the model is not continuous.
HoverModel discretize_zoh(const HoverModel& continuous, double dt_s);

/// Options of the Riccati solver.
struct DareOptions {
  int max_iterations = 60;   ///< doubling steps (each squares the convergence factor)
  double tolerance = 1e-13;  ///< relative change of the iterate at convergence
};

/// Stabilising solution of the DARE P = A'PA - A'PB (R + B'PB)^-1 B'PA + Q.
struct DareResult {
  Eigen::MatrixXd p;  ///< P (symmetric positive semidefinite)
  Eigen::MatrixXd k;  ///< LQR gain K = (R + B'PB)^-1 B'PA (u = -K x)
  int iterations = 0;
  double residual = 0.0;  ///< max |DARE residual| / max(1, |P|_max)
  bool converged = false;
};

/// Structure-preserving doubling algorithm (Chu, Fan, Lin 2005): with A_0 = A, G_0 = B R^-1 B',
/// H_0 = Q, iterate W = I + G H, A+ = A W^-1 A, G+ = G + A W^-1 G A', H+ = H + A' H W^-1 A;
/// H_k converges quadratically to P when (A, B) is stabilisable and (Q, A) detectable.
/// R must be positive definite. Setup-time code: allocates.
DareResult solve_dare(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                      const Eigen::MatrixXd& r, const DareOptions& options = {});

/// max |A'PA - A'PB (R + B'PB)^-1 B'PA + Q - P| (absolute).
double dare_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                     const Eigen::MatrixXd& r, const Eigen::MatrixXd& p);

}  // namespace mavmpc
