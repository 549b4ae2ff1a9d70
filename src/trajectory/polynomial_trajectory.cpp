#include "mavmpc/trajectory/polynomial_trajectory.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <vector>

#include "mavmpc/core/config_error.hpp"
#include "trajectory/poly_eval.hpp"
#include "trajectory/trajectory_ranges.hpp"

namespace mavmpc {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// j! / (j - k)!, the factor of s^(j-k) in the k-th derivative of s^j (0 if k > j).
double falling(int j, int k) {
  if (k > j) return 0.0;
  double f = 1.0;
  for (int i = 0; i < k; ++i) f *= static_cast<double>(j - i);
  return f;
}

// Cost matrix on s in [0, 1]: int_0^1 (d^r/ds^r sum_j b_j s^j)^2 ds = b^T Q b.
Eigen::MatrixXd unit_cost_matrix(int r) {
  const int n = 2 * r;
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(n, n);
  for (int j = r; j < n; ++j) {
    for (int l = r; l < n; ++l) q(j, l) = falling(j, r) * falling(l, r) / (j + l - 2 * r + 1);
  }
  return q;
}

// Maps the 2r coefficients of s^j to [d^k/ds^k at s = 0 (k < r); d^k/ds^k at s = 1 (k < r)].
Eigen::MatrixXd unit_hermite_matrix(int r) {
  const int n = 2 * r;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < r; ++k) {
    a(k, k) = falling(k, k);
    for (int j = k; j < n; ++j) a(r + k, j) = falling(j, k);
  }
  return a;
}

// A symmetric band matrix: entry (i, j) with |i - j| <= w stored once, as lower(i, i - j).
class SymmetricBand {
 public:
  SymmetricBand(int size, int half_width)
      : n_(size), w_(half_width), lower_(static_cast<std::size_t>(size) * (half_width + 1), 0.0) {}
  int size() const { return n_; }
  int half_width() const { return w_; }
  double& at(int i, int j) {  // requires 0 <= i - j <= w
    return lower_[static_cast<std::size_t>(i) * (w_ + 1) + static_cast<std::size_t>(i - j)];
  }
  double get(int i, int j) const {
    if (i < j) std::swap(i, j);
    if (i - j > w_) return 0.0;
    return lower_[static_cast<std::size_t>(i) * (w_ + 1) + static_cast<std::size_t>(i - j)];
  }

  // Solves M x = b in place (b becomes x) for a symmetric positive definite M, by a band
  // Cholesky factorisation: O(n w^2) time, O(n w) memory. The matrix is first scaled to a unit
  // diagonal, which keeps the factorisation accurate when segment times differ by orders of
  // magnitude (the entries scale with T^(1-2r)). Returns false if M is not positive definite.
  bool solve_spd(std::vector<double>* b) {
    std::vector<double> scale(static_cast<std::size_t>(n_));
    for (int i = 0; i < n_; ++i) {
      const double d = at(i, i);
      if (!(d > 0.0)) return false;
      scale[i] = 1.0 / std::sqrt(d);
    }
    for (int i = 0; i < n_; ++i) {
      for (int j = std::max(0, i - w_); j <= i; ++j) at(i, j) *= scale[i] * scale[j];
    }
    for (int i = 0; i < n_; ++i) {  // L L^T, L stored over the lower band
      for (int j = std::max(0, i - w_); j <= i; ++j) {
        double sum = at(i, j);
        for (int k = std::max(0, i - w_); k < j; ++k) sum -= at(i, k) * at(j, k);
        if (i == j) {
          if (!(sum > 0.0)) return false;
          at(i, i) = std::sqrt(sum);
        } else {
          at(i, j) = sum / at(j, j);
        }
      }
    }
    std::vector<double>& x = *b;
    for (int i = 0; i < n_; ++i) x[i] *= scale[i];
    for (int i = 0; i < n_; ++i) {  // L y = b
      double sum = x[i];
      for (int k = std::max(0, i - w_); k < i; ++k) sum -= at(i, k) * x[k];
      x[i] = sum / at(i, i);
    }
    for (int i = n_ - 1; i >= 0; --i) {  // L^T x = y
      double sum = x[i];
      for (int k = i + 1; k <= std::min(n_ - 1, i + w_); ++k) sum -= at(k, i) * x[k];
      x[i] = sum / at(i, i);
    }
    for (int i = 0; i < n_; ++i) x[i] *= scale[i];
    return true;
  }

 private:
  int n_;
  int w_;
  std::vector<double> lower_;
};

// One channel of the closed-form solve (Richter, Bry & Roy 2013, sec. 3): the unknowns are the
// derivatives 0..r-1 at every knot, d = [knot 0: d0..d_{r-1}, knot 1: ...]. Segment i's
// coefficients in s = tau / T_i are b_i = A^-1 S_i [d_i; d_{i+1}] with S_i = diag(T_i^k), and
// its cost is T_i^(1-2r) b_i^T Q b_i (the chain rule d/dt = T^-1 d/ds). Fixed entries: the
// given knot values, and derivatives 1..r-1 at both ends (zero: rest to rest). The rest are
// free and minimise the quadratic cost d^T R d: R_ff d_f = -R_fp d_p. A segment couples only
// its two knots, so R is a band matrix of half-width 2r - 1, and so is R_ff (the free indices
// in order): the solve is linear in the number of waypoints.
RowMatrix solve_channel(const std::vector<double>& times, int r,
                        const std::vector<std::optional<double>>& values) {
  const int m = static_cast<int>(times.size());
  const int n = 2 * r;
  const int k_total = (m + 1) * r;
  const int w = n - 1;
  const Eigen::MatrixXd a_inv = unit_hermite_matrix(r).inverse();
  const Eigen::MatrixXd q = unit_cost_matrix(r);
  const Eigen::MatrixXd h_unit = a_inv.transpose() * q * a_inv;

  SymmetricBand big_r(k_total, w);
  for (int i = 0; i < m; ++i) {
    Eigen::VectorXd scale(n);
    for (int k = 0; k < r; ++k) scale[k] = scale[r + k] = std::pow(times[i], k);
    const Eigen::MatrixXd h_seg =
        std::pow(times[i], 1 - 2 * r) * scale.asDiagonal() * h_unit * scale.asDiagonal();
    const int first = i * r;  // knots i and i+1 are contiguous in d
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b <= a; ++b) big_r.at(first + a, first + b) += h_seg(a, b);
    }
  }

  std::vector<int> free;
  std::vector<bool> is_free(static_cast<std::size_t>(k_total), false);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(k_total);
  for (int knot = 0; knot <= m; ++knot) {
    for (int k = 0; k < r; ++k) {
      const int idx = knot * r + k;
      if (k == 0 && values[knot].has_value()) {
        d[idx] = *values[knot];  // fixed
      } else if (k > 0 && (knot == 0 || knot == m)) {
        // fixed: d[idx] = 0
      } else {
        free.push_back(idx);
        is_free[idx] = true;
      }
    }
  }
  if (!free.empty()) {
    const int nf = static_cast<int>(free.size());
    SymmetricBand r_ff(nf, w);
    std::vector<double> rhs(static_cast<std::size_t>(nf), 0.0);
    for (int a = 0; a < nf; ++a) {
      const int i = free[a];
      for (int b = std::max(0, a - w); b <= a; ++b) r_ff.at(a, b) = big_r.get(i, free[b]);
      // -R_fp d_p: the fixed entries of d near i (the band), the free ones being zero here.
      for (int j = std::max(0, i - w); j <= std::min(k_total - 1, i + w); ++j) {
        if (!is_free[j]) rhs[a] -= big_r.get(i, j) * d[j];
      }
    }
    // R_ff is symmetric positive definite (a zero-cost free perturbation would be a
    // polynomial of degree < r with zero end derivatives through the fixed values, i.e. zero).
    if (!r_ff.solve_spd(&rhs)) {
      throw ConfigError(
          "polynomial trajectory: the minimum-derivative problem is singular "
          "(segment_times_s too far apart to solve in double precision)");
    }
    for (int a = 0; a < nf; ++a) d[free[a]] = rhs[a];
  }

  RowMatrix coefs(m, n);
  for (int i = 0; i < m; ++i) {
    Eigen::VectorXd local = d.segment(static_cast<Eigen::Index>(i) * r, n);
    for (int k = 0; k < r; ++k) {
      local[k] *= std::pow(times[i], k);
      local[r + k] *= std::pow(times[i], k);
    }
    coefs.row(i) = (a_inv * local).transpose();
  }
  return coefs;
}

}  // namespace

PolynomialTrajectory::PolynomialTrajectory(const std::vector<Waypoint>& waypoints,
                                           const std::vector<double>& segment_times_s,
                                           PolynomialOrder order)
    : order_(order), degree_(order == PolynomialOrder::kMinimumSnap ? 7 : 5) {
  const std::string where = "polynomial trajectory";
  if (waypoints.size() < 2) {
    throw ConfigError(where + ": needs at least 2 waypoints, got " +
                      std::to_string(waypoints.size()));
  }
  if (waypoints.size() > kMaxPolynomialWaypoints) {
    throw ConfigError(where + ": 'waypoints' has " + std::to_string(waypoints.size()) +
                      " waypoints: at most " + std::to_string(kMaxPolynomialWaypoints) +
                      " (use a CSV trajectory for more)");
  }
  if (segment_times_s.size() != waypoints.size() - 1) {
    throw ConfigError(where + ": " + std::to_string(waypoints.size()) + " waypoints need " +
                      std::to_string(waypoints.size() - 1) + " segment times, got " +
                      std::to_string(segment_times_s.size()));
  }
  for (std::size_t i = 0; i < segment_times_s.size(); ++i) {
    require_in_range(where, "segment_times_s[" + std::to_string(i) + "]", segment_times_s[i],
                     Range::open_closed(0.0, 1e6));
  }
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const std::string key = "waypoints[" + std::to_string(i) + "].";
    require_each_in_range(where, key + "position_m", waypoints[i].position_m,
                          detail::trajectory_position_range());
    if (waypoints[i].yaw_rad) {
      require_angle_in_range_deg(where, key + "yaw_deg", *waypoints[i].yaw_rad,
                                 detail::trajectory_angle_range_deg());
    }
  }
  segment_times_s_ = segment_times_s;
  knot_times_s_.assign(1, 0.0);
  for (double t : segment_times_s_) knot_times_s_.push_back(knot_times_s_.back() + t);

  const int r = degree_ == 7 ? 4 : 3;
  std::vector<std::optional<double>> values(waypoints.size());
  for (int axis = 0; axis < 3; ++axis) {
    for (std::size_t i = 0; i < waypoints.size(); ++i) values[i] = waypoints[i].position_m[axis];
    coefs_[axis] = solve_channel(segment_times_s_, r, values);
  }
  // Yaw: unwrap each given yaw against the previous given one (short way round), minimum jerk.
  bool any_yaw = false;
  double last = 0.0;
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    values[i].reset();
    if (waypoints[i].yaw_rad) {
      last = any_yaw ? last + wrap_angle(*waypoints[i].yaw_rad - last) : *waypoints[i].yaw_rad;
      values[i] = last;
      any_yaw = true;
    }
  }
  if (any_yaw) {
    yaw_coefs_ = solve_channel(segment_times_s_, 3, values);
  } else {
    yaw_coefs_ = CoefMatrix::Zero(segments(), 6);
  }
}

double PolynomialTrajectory::eval(const CoefMatrix& coefs, int segment, double tau,
                                  int order) const {
  const double t_seg = segment_times_s_[segment];
  const double ds = detail::poly_derivative(coefs.row(segment).data(),
                                            static_cast<int>(coefs.cols()), tau / t_seg, order);
  return ds / std::pow(t_seg, order);
}

Vec3 PolynomialTrajectory::segment_derivative(int segment, double tau, int order) const {
  return Vec3(eval(coefs_[0], segment, tau, order), eval(coefs_[1], segment, tau, order),
              eval(coefs_[2], segment, tau, order));
}

double PolynomialTrajectory::segment_yaw_derivative(int segment, double tau, int order) const {
  return eval(yaw_coefs_, segment, tau, order);
}

int PolynomialTrajectory::locate(double t) const {
  const auto it = std::upper_bound(knot_times_s_.begin(), knot_times_s_.end(), t);
  const int seg = static_cast<int>(it - knot_times_s_.begin()) - 1;
  return std::clamp(seg, 0, segments() - 1);
}

ReferencePoint PolynomialTrajectory::sample(double t) const {
  ReferencePoint p;
  p.time_s = t;
  if (!(t > 0.0)) {  // before the start (or NaN): the first waypoint at rest
    p.position_m = segment_derivative(0, 0.0, 0);
    p.yaw_rad = wrap_angle(segment_yaw_derivative(0, 0.0, 0));
    return p;
  }
  if (t >= duration_s()) {
    const int last = segments() - 1;
    p.position_m = segment_derivative(last, segment_times_s_[last], 0);
    p.yaw_rad = wrap_angle(segment_yaw_derivative(last, segment_times_s_[last], 0));
    return p;
  }
  const int seg = locate(t);
  const double tau = t - knot_times_s_[seg];
  p.position_m = segment_derivative(seg, tau, 0);
  p.velocity_mps = segment_derivative(seg, tau, 1);
  p.acceleration_mps2 = segment_derivative(seg, tau, 2);
  p.yaw_rad = wrap_angle(segment_yaw_derivative(seg, tau, 0));
  p.yaw_rate_radps = segment_yaw_derivative(seg, tau, 1);
  return p;
}

double PolynomialTrajectory::cost() const {
  const int r = degree_ == 7 ? 4 : 3;
  const Eigen::MatrixXd q = unit_cost_matrix(r);
  double total = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    for (int i = 0; i < segments(); ++i) {
      const Eigen::VectorXd b = coefs_[axis].row(i).transpose();
      total += std::pow(segment_times_s_[i], 1 - 2 * r) * b.dot(q * b);
    }
  }
  return total;
}

}  // namespace mavmpc
