#include "mavmpc/sim/attitude_controller.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace mavmpc {

namespace {

// Interval [lo, hi] of s such that every lower <= base_i + s dir_i <= upper. Returns false if
// empty. dir_i == 0 only constrains base_i.
bool feasible_interval(const RotorVector& base, const RotorVector& dir, double lower, double upper,
                       double* lo, double* hi) {
  *lo = -1e300;
  *hi = 1e300;
  for (Eigen::Index i = 0; i < base.size(); ++i) {
    const double d = dir(i);
    if (std::abs(d) < 1e-300) {
      if (base(i) < lower || base(i) > upper) return false;
      continue;
    }
    double a = (lower - base(i)) / d;
    double b = (upper - base(i)) / d;
    if (a > b) std::swap(a, b);
    *lo = std::max(*lo, a);
    *hi = std::min(*hi, b);
  }
  return *lo <= *hi;
}

bool within(const RotorVector& n_sq, double lower, double upper) {
  return n_sq.minCoeff() >= lower && n_sq.maxCoeff() <= upper;
}

}  // namespace

AttitudeController::AttitudeController(const VehicleParams& vehicle)
    : gains_(vehicle.attitude_controller),
      inertia_(vehicle.inertia_kgm2),
      mass_kg_(vehicle.mass_kg),
      allocation_(vehicle),
      period_s_(1.0 / vehicle.attitude_controller.rate_hz),
      max_thrust_n_(vehicle.max_rotor_thrust_n()),
      n_sq_min_(vehicle.rotor_speed_min_radps * vehicle.rotor_speed_min_radps),
      n_sq_max_(vehicle.rotor_speed_max_radps * vehicle.rotor_speed_max_radps) {
  lost_ = RotorVector::Zero(allocation_.rotor_count());
}

bool AttitudeController::set_rotor_lost(int rotor_index, bool lost) {
  const int n = allocation_.rotor_count();
  if (rotor_index < 0 || rotor_index >= n) return false;
  RotorVector mask = lost_;
  mask(rotor_index) = lost ? 1.0 : 0.0;
  if (mask.sum() == 0.0) {
    lost_ = mask;
    degraded_ = false;
    return true;
  }
  using RotorMatrix =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRotors, kMaxRotors>;
  RotorMatrix healthy = RotorMatrix::Zero(n, n);
  for (int i = 0; i < n; ++i) healthy(i, i) = 1.0 - mask(i);
  const AllocationMatrix a = allocation_.matrix() * healthy;  // lost columns zeroed
  const Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxRotors> a3 = a.topRows<3>();
  const Mat3 m = a3 * a3.transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(m);  // ascending eigenvalues
  if (!(eig.eigenvalues()(0) > 1e-9 * eig.eigenvalues()(2))) return false;
  // Least-norm thrust/roll/pitch allocation over the healthy rotors.
  const Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxRotors, 3> p3 =
      a3.transpose() * m.inverse();
  // Pure yaw: the yaw row projected onto the null space of the first three rows (healthy rotors
  // only), scaled to unit yaw torque.
  const RotorMatrix null_proj = healthy * (RotorMatrix::Identity(n, n) - p3 * a3) * healthy;
  const RotorVector v = null_proj * a.row(3).transpose();
  const double yaw_gain = a.row(3).transpose().dot(v);
  degraded_inverse_.resize(n, 4);
  degraded_inverse_.leftCols<3>() = p3;
  degraded_inverse_.col(3) =
      yaw_gain > 1e-9 * a.row(3).squaredNorm() ? RotorVector(v / yaw_gain) : RotorVector::Zero(n);
  yaw_row_ = a.row(3);
  lost_ = mask;
  degraded_ = true;
  return true;
}

void AttitudeController::reset() {
  previous_rate_.setZero();
  has_previous_rate_ = false;
  desired_body_rate_.setZero();
}

bool AttitudeController::update(const AttitudeCommand& command_in, const Quat& attitude,
                                const Vec3& body_rate_radps, RotorVector* rotor_speed_command) {
  AttitudeCommand command = command_in;
  if (!is_finite(command)) {
    command = AttitudeCommand{};
    command.thrust_n = mass_kg_ * kGravity;
  }
  const EulerAngles e = euler_from_quaternion(attitude);
  const double roll_rate_des =
      gains_.roll_p * (gains_.roll_command_scale * command.roll_rad - e.roll_rad);
  const double pitch_rate_des =
      gains_.pitch_p * (gains_.pitch_command_scale * command.pitch_rad - e.pitch_rad);
  const double yaw_rate_des = command.yaw_rate_radps;
  // ZYX Euler rates -> body rates.
  const double sp = std::sin(e.roll_rad), cp = std::cos(e.roll_rad);
  const double st = std::sin(e.pitch_rad), ct = std::cos(e.pitch_rad);
  desired_body_rate_ =
      Vec3(roll_rate_des - st * yaw_rate_des, cp * pitch_rate_des + sp * ct * yaw_rate_des,
           -sp * pitch_rate_des + cp * ct * yaw_rate_des);

  const Vec3 rate_p(gains_.rate_p_roll, gains_.rate_p_pitch, gains_.rate_p_yaw);
  Vec3 alpha = rate_p.cwiseProduct(desired_body_rate_ - body_rate_radps);
  if (gains_.rate_d > 0.0 && has_previous_rate_) {
    alpha -= gains_.rate_d * (body_rate_radps - previous_rate_) / period_s_;
  }
  previous_rate_ = body_rate_radps;
  has_previous_rate_ = true;
  const Vec3 j_omega = inertia_ * body_rate_radps;
  const Vec3 torque = inertia_ * alpha + body_rate_radps.cross(j_omega);  // cancels eq. (3d) term

  Wrench w;
  w(0) = std::clamp(command.thrust_n, 0.0, max_thrust_n_);
  w.tail<3>() = torque;
  return allocate(w, rotor_speed_command);
}

bool AttitudeController::allocate(const Wrench& wrench, RotorVector* rotor_speed_command) const {
  const InverseAllocationMatrix& inv = degraded_ ? degraded_inverse_ : allocation_.inverse();
  RotorVector thrust_part = inv.col(0) * wrench(0);
  const RotorVector tilt_part = inv.col(1) * wrench(1) + inv.col(2) * wrench(2);
  RotorVector yaw_part = inv.col(3) * wrench(3);
  if (degraded_) {
    // The thrust/roll/pitch part makes some yaw torque of its own; the yaw column corrects it
    // towards the demand. Lost rotors sit at idle, which every limit check accepts.
    yaw_part = inv.col(3) * (wrench(3) - yaw_row_.transpose().dot(thrust_part + tilt_part));
    thrust_part += n_sq_min_ * lost_;
  }
  RotorVector n_sq = thrust_part + tilt_part + yaw_part;
  bool saturated = false;
  if (!within(n_sq, n_sq_min_, n_sq_max_)) {
    saturated = true;
    RotorVector base = thrust_part + tilt_part;
    double lo = 0.0, hi = 0.0;
    if (within(base, n_sq_min_, n_sq_max_)) {
      // Reduce the yaw torque first: largest yaw fraction in [0, 1] that fits.
      feasible_interval(base, yaw_part, n_sq_min_, n_sq_max_, &lo, &hi);
      n_sq = base + std::clamp(hi, 0.0, 1.0) * yaw_part;
    } else {
      // No yaw torque; shift the collective thrust (along the thrust column) so the roll/pitch
      // torque fits, scaling the torque down if even that is not enough.
      const RotorVector dir = inv.col(0);
      double scale = 1.0;
      if (!feasible_interval(base, dir, n_sq_min_, n_sq_max_, &lo, &hi)) {
        double good = 0.0, bad = 1.0;  // bisection on the torque scale
        for (int it = 0; it < 40; ++it) {
          const double mid = 0.5 * (good + bad);
          const RotorVector trial = thrust_part + mid * tilt_part;
          if (feasible_interval(trial, dir, n_sq_min_, n_sq_max_, &lo, &hi)) {
            good = mid;
          } else {
            bad = mid;
          }
        }
        scale = good;
        base = thrust_part + scale * tilt_part;
        if (!feasible_interval(base, dir, n_sq_min_, n_sq_max_, &lo, &hi)) lo = hi = 0.0;
      }
      const double shift = std::min(std::max(0.0, lo), hi);  // smallest thrust change
      n_sq = base + shift * dir;
    }
  }
  rotor_speed_command->resize(n_sq.size());
  for (Eigen::Index i = 0; i < n_sq.size(); ++i) {
    (*rotor_speed_command)(i) = std::sqrt(std::clamp(n_sq(i), n_sq_min_, n_sq_max_));
  }
  return saturated;
}

}  // namespace mavmpc
