#include "mavmpc/model/linear_model.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <unsupported/Eigen/MatrixFunctions>

#include "mavmpc/core/config_error.hpp"

namespace mavmpc {

HoverModel hover_model_continuous(const VehicleParams& vehicle) {
  using namespace hover_index;
  const auto& att = vehicle.attitude_model;
  require_in_range("vehicle", "mass_kg", vehicle.mass_kg, Range::positive());
  require_in_range("vehicle", "attitude_model.roll_time_constant_s", att.roll_time_constant_s,
                   Range::positive());
  require_in_range("vehicle", "attitude_model.pitch_time_constant_s", att.pitch_time_constant_s,
                   Range::positive());
  require_in_range("vehicle", "rotor_drag_coefficient", vehicle.rotor_drag_coefficient,
                   Range::non_negative());

  HoverModel m;
  const double g = kGravity;
  const double drag = vehicle.rotor_drag_coefficient * g;  // k_D f_T / m at hover, f_T = m g
  for (int i = 0; i < 3; ++i) m.a(kPx + i, kVx + i) = 1.0;
  // eq. (3b) linearised at hover with psi = 0: thrust tilt and lumped rotor drag.
  m.a(kVx, kPitch) = g;
  m.a(kVy, kRoll) = -g;
  m.a(kVx, kVx) = -drag;
  m.a(kVy, kVy) = -drag;
  m.b(kVz, kThrust) = 1.0;
  // eq. (5): first-order closed-loop attitude response.
  m.a(kRoll, kRoll) = -1.0 / att.roll_time_constant_s;
  m.a(kPitch, kPitch) = -1.0 / att.pitch_time_constant_s;
  m.b(kRoll, kRollCmd) = att.roll_gain / att.roll_time_constant_s;
  m.b(kPitch, kPitchCmd) = att.pitch_gain / att.pitch_time_constant_s;
  // eq. (8): external force enters the velocity.
  for (int i = 0; i < 3; ++i) m.b_d(kVx + i, i) = 1.0 / vehicle.mass_kg;
  m.dt_s = 0.0;
  return m;
}

HoverModel discretize_zoh(const HoverModel& continuous, double dt_s) {
  require_in_range("discretize_zoh", "dt_s", dt_s, Range::positive());
  if (continuous.dt_s != 0.0) {
    throw ConfigError("discretize_zoh: model is already discrete (dt_s = " +
                      format_number(continuous.dt_s) + "), expected a continuous model");
  }
  constexpr int nx = kHoverStateSize;
  constexpr int nw = kHoverInputSize + kHoverDisturbanceSize;
  // exp([[A, [B B_d]], [0, 0]] dt) = [[A_d, [B_d_zoh ...]], [0, I]].
  Eigen::Matrix<double, nx + nw, nx + nw> aug = Eigen::Matrix<double, nx + nw, nx + nw>::Zero();
  aug.topLeftCorner<nx, nx>() = continuous.a;
  aug.block<nx, kHoverInputSize>(0, nx) = continuous.b;
  aug.block<nx, kHoverDisturbanceSize>(0, nx + kHoverInputSize) = continuous.b_d;
  const Eigen::MatrixXd e = (Eigen::MatrixXd(aug) * dt_s).exp();
  HoverModel d;
  d.a = e.topLeftCorner<nx, nx>();
  d.b = e.block<nx, kHoverInputSize>(0, nx);
  d.b_d = e.block<nx, kHoverDisturbanceSize>(0, nx + kHoverInputSize);
  d.dt_s = dt_s;
  return d;
}

double dare_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                     const Eigen::MatrixXd& r, const Eigen::MatrixXd& p) {
  const Eigen::MatrixXd bpa = b.transpose() * p * a;
  const Eigen::MatrixXd s = r + b.transpose() * p * b;
  const Eigen::MatrixXd res = a.transpose() * p * a - bpa.transpose() * s.ldlt().solve(bpa) + q - p;
  return res.cwiseAbs().maxCoeff();
}

DareResult solve_dare(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                      const Eigen::MatrixXd& r, const DareOptions& options) {
  const Eigen::Index n = a.rows();
  if (a.cols() != n || b.rows() != n || q.rows() != n || q.cols() != n || r.rows() != b.cols() ||
      r.cols() != b.cols()) {
    throw ConfigError("solve_dare: inconsistent matrix sizes");
  }
  const Eigen::LLT<Eigen::MatrixXd> r_llt(r);
  if (r_llt.info() != Eigen::Success) {
    throw ConfigError("solve_dare: input weight R must be positive definite");
  }
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd ak = a;
  Eigen::MatrixXd gk = b * r_llt.solve(b.transpose());
  Eigen::MatrixXd hk = q;
  DareResult out;
  for (int it = 1; it <= options.max_iterations; ++it) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> w(eye + gk * hk);
    const Eigen::MatrixXd w_a = w.solve(ak);  // W^-1 A
    const Eigen::MatrixXd w_g = w.solve(gk);  // W^-1 G
    Eigen::MatrixXd h_next = hk + ak.transpose() * hk * w_a;
    Eigen::MatrixXd g_next = gk + ak * w_g * ak.transpose();
    ak = ak * w_a;
    h_next = 0.5 * (h_next + h_next.transpose()).eval();
    g_next = 0.5 * (g_next + g_next.transpose()).eval();
    const double change = (h_next - hk).cwiseAbs().maxCoeff();
    const double scale = std::max(1.0, h_next.cwiseAbs().maxCoeff());
    hk = std::move(h_next);
    gk = std::move(g_next);
    out.iterations = it;
    if (!hk.allFinite()) break;
    if (change <= options.tolerance * scale) {
      out.converged = true;
      break;
    }
  }
  out.p = hk;
  const Eigen::MatrixXd s = r + b.transpose() * hk * b;
  out.k = s.ldlt().solve(b.transpose() * hk * a);
  out.residual = out.p.allFinite()
                     ? dare_residual(a, b, q, r, out.p) / std::max(1.0, out.p.cwiseAbs().maxCoeff())
                     : std::numeric_limits<double>::infinity();
  return out;
}

}  // namespace mavmpc
