#pragma once
/// \file Minimum-snap / minimum-jerk piecewise polynomials through waypoints.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "mavmpc/trajectory/trajectory.hpp"

namespace mavmpc {

/// One waypoint: a position and, optionally, a yaw.
struct Waypoint {
  Vec3 position_m = Vec3::Zero();
  /// Yaw at the waypoint [rad]; empty leaves it free (the optimiser chooses it). If no
  /// waypoint has a yaw, yaw is 0 throughout.
  std::optional<double> yaw_rad;
};

/// Which derivative's squared integral the position polynomials minimise.
enum class PolynomialOrder {
  kMinimumSnap,  ///< degree 7, minimises int |p''''|^2; C^3 imposed, C^6 at the optimum
  kMinimumJerk,  ///< degree 5, minimises int |p'''|^2; C^2 imposed, C^4 at the optimum
};

/// Piecewise polynomial through waypoints with fixed segment durations, solved in closed form
/// as in Richter, Bry & Roy (2013): per axis the derivatives 0..r-1 at the knots are the
/// unknowns (shared by neighbouring segments, which makes them continuous), positions are
/// fixed at the waypoints, derivatives 1..r-1 are zero at both ends (rest to rest: velocity,
/// acceleration and, for minimum snap, jerk), the interior derivatives are free and chosen to
/// minimise sum_i int_0^T_i |p^(r)|^2 dt, a linear solve with the segment cost matrices. A
/// segment couples only its two knots, so the system is a band matrix (half-width 2r - 1),
/// solved by a band Cholesky factorisation in time and memory linear in the waypoints.
///
/// Yaw is a minimum-jerk polynomial (degree 5) through the waypoint yaws, unwrapped first so
/// each step between given yaws takes the short way (170 deg -> -170 deg passes through 180
/// deg); the output is wrapped to (-pi, pi], yaw_rate is its derivative.
/// Most waypoints a polynomial trajectory takes (about 30 MB of coefficients; a CSV trajectory
/// takes millions of rows).
inline constexpr std::size_t kMaxPolynomialWaypoints = 100000;

class PolynomialTrajectory : public Trajectory {
 public:
  /// Throws ConfigError for fewer than 2 or more than kMaxPolynomialWaypoints waypoints,
  /// segment_times_s.size() !=
  /// waypoints.size() - 1, a segment time not in (0, 1e6] s, a position beyond 1e6 m or a yaw
  /// beyond 3600 deg either way (NaN and infinity included).
  PolynomialTrajectory(const std::vector<Waypoint>& waypoints,
                       const std::vector<double>& segment_times_s,
                       PolynomialOrder order = PolynomialOrder::kMinimumSnap);

  ReferencePoint sample(double t) const override;
  /// Sum of the segment times [s].
  double duration_s() const override { return knot_times_s_.back(); }

  int segments() const { return static_cast<int>(segment_times_s_.size()); }
  PolynomialOrder order() const { return order_; }
  /// Polynomial degree of the position pieces (7 or 5).
  int degree() const { return degree_; }
  /// Start time of every knot (waypoint) [s]: 0, T_0, T_0 + T_1, ...
  const std::vector<double>& knot_times_s() const { return knot_times_s_; }
  /// The order-th time derivative of position inside one segment at local time tau in
  /// [0, T_segment] (evaluated on that segment's polynomial, so tau = 0 and tau = T give the
  /// one-sided limits at the knots). order 0..degree().
  Vec3 segment_derivative(int segment, double tau, int order) const;
  /// The order-th time derivative of the unwrapped yaw inside one segment [rad/s^order].
  double segment_yaw_derivative(int segment, double tau, int order) const;
  /// sum_i int |p^(r)|^2 dt over all segments and axes, r = 4 (snap) or 3 (jerk): the value
  /// the solve minimised (computed exactly from the coefficients).
  double cost() const;

 private:
  using CoefMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  double eval(const CoefMatrix& coefs, int segment, double tau, int order) const;
  int locate(double t) const;

  PolynomialOrder order_;
  int degree_;
  std::vector<double> segment_times_s_;
  std::vector<double> knot_times_s_;
  // Per axis: row i holds segment i's coefficients of s^j, s = tau / T_i in [0, 1].
  CoefMatrix coefs_[3];
  CoefMatrix yaw_coefs_;
};

}  // namespace mavmpc
