#pragma once
/// \file Rotor allocation (eq. 2 and 3d): the 4 x N_r matrix A that maps squared rotor speeds to
/// the body wrench [collective thrust; roll, pitch, yaw torque], and its pseudo-inverse.

#include <Eigen/Core>

#include "mavmpc/model/vehicle_params.hpp"

namespace mavmpc {

/// Largest number of rotors the fixed-capacity rotor vectors hold (octocopters and below).
constexpr int kMaxRotors = 8;

/// Per-rotor quantities (speeds, squared speeds, forces): dynamic size up to kMaxRotors, stored
/// inline so that arithmetic on them never touches the heap.
using RotorVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRotors, 1>;
/// Body wrench [T; tau_x; tau_y; tau_z] in [N; N m; N m; N m].
using Wrench = Eigen::Vector4d;
/// The allocation matrix A of eq. (3d) (with the thrust row on top): 4 x N_r.
using AllocationMatrix = Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, kMaxRotors>;
/// Its pseudo-inverse A^+ = A^T (A A^T)^-1: N_r x 4.
using InverseAllocationMatrix = Eigen::Matrix<double, Eigen::Dynamic, 4, 0, kMaxRotors, 4>;

/// Immutable allocation built once from the airframe geometry.
///
/// Rotor i at r_i (body frame) produces F_i = k_n n_i^2 e_z (eq. 2a) and the reaction moment
/// s_i k_m F_i e_z (eq. 2b, s_i = yaw_moment_sign). Column i of A is
/// [k_n; (r_i x k_n e_z); s_i k_m k_n], i.e. thrust, roll torque k_n y_i, pitch torque -k_n x_i,
/// yaw torque s_i k_m k_n.
class Allocation {
 public:
  /// Throws ConfigError if the vehicle has fewer than 4 or more than kMaxRotors rotors, or if the
  /// geometry cannot produce every wrench (A not of full row rank).
  explicit Allocation(const VehicleParams& vehicle);

  int rotor_count() const { return static_cast<int>(matrix_.cols()); }
  /// A (4 x N_r).
  const AllocationMatrix& matrix() const { return matrix_; }
  /// A^+ (N_r x 4), precomputed.
  const InverseAllocationMatrix& inverse() const { return inverse_; }

  /// Wrench A n^2 produced by the squared rotor speeds [rad^2/s^2].
  Wrench wrench(const RotorVector& rotor_speed_squared) const {
    return matrix_ * rotor_speed_squared;
  }
  /// Least-norm squared rotor speeds A^+ w giving the wrench (may be negative or beyond limits).
  RotorVector rotor_speed_squared(const Wrench& wrench) const { return inverse_ * wrench; }
  /// Squared rotor speeds of the hover equilibrium: thrust m g, zero torque.
  RotorVector hover_rotor_speed_squared(double thrust_n) const {
    return inverse_.col(0) * thrust_n;
  }

 private:
  AllocationMatrix matrix_;
  InverseAllocationMatrix inverse_;
};

}  // namespace mavmpc
