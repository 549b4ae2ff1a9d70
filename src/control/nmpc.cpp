#include "mavmpc/control/nmpc.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "control/mpc_common.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/model/linear_model.hpp"
#include "qp/condensed_stage_qp_impl.hpp"

namespace mavmpc {

template class CondensedStageQp<9, 3, 8, NmpcTransitionProducts>;
namespace {

using mpc_detail::finite_point;
using mpc_detail::qp_settings;
using mpc_detail::validated;
using mpc_detail::yaw_settings;

void check_vehicle(const VehicleParams& v) { mpc_detail::check_vehicle(v, "nmpc vehicle"); }

using Clock = std::chrono::steady_clock;
using Dyn = AttitudeLoopDynamics;
constexpr int kNx = Dyn::kStateSize;

double elapsed_us(Clock::time_point since) {
  return std::chrono::duration<double, std::micro>(Clock::now() - since).count();
}

// W9 = T' W8 T with T the map from the NMPC state (p, v, phi, theta, psi) to the hover model's
// (p, v, phi_I, theta_I): the inverse of eq. (6) at the yaw psi, no dependence on psi itself.
NonlinearMpc::StateMatrix rotate_weight(const HoverStateMatrix& w8, double yaw) {
  // T = blkdiag(I_6, Rot, 0) with Rot = [c -s; s c] (eq. 6 inverted), so T' W8 T only touches the
  // attitude rows and columns: done blockwise instead of as two dense 8 x 9 products.
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix2d rot;
  rot << c, -s, s, c;
  NonlinearMpc::StateMatrix w = NonlinearMpc::StateMatrix::Zero();
  w.topLeftCorner<6, 6>() = w8.topLeftCorner<6, 6>();
  w.block<6, 2>(0, Dyn::kRoll).noalias() = w8.block<6, 2>(0, 6) * rot;
  w.block<2, 6>(Dyn::kRoll, 0) = w.block<6, 2>(0, Dyn::kRoll).transpose();
  w.block<2, 2>(Dyn::kRoll, Dyn::kRoll).noalias() = rot.transpose() * w8.block<2, 2>(6, 6) * rot;
  return 0.5 * (w + w.transpose());
}

// The inputs never reach the yaw (eq. 5c integrates the held yaw-rate command): the QP runs on
// the leading kNr states (p, v, phi, theta), StageQpSolver's NR. On (phi, theta), A_k is diagonal
// (the roll and pitch responses of eq. (5) are decoupled: exactly for RK4, to rounding for GL4).

// The curvature the Gauss-Newton Hessian leaves out where it matters: the thrust direction
// R(phi, theta, psi) e_z is concave in the tilt (the lift T cos(phi) cos(theta) is largest
// upright). With the thrust at its bound the tilt is the only lever on the lift, and the
// Gauss-Newton model, linear in the tilt, then promises ever more lift from a step through
// upright: the iterate flips the roll and pitch commands between +a and -a every tick (a
// 2-cycle: the NEO at 98.6 % hover thrust). The exact Hessian of the Lagrangian
// adds lambda_k+1' d2F/dx_k^2; on the tilt block, with F's velocity and position rows
// ~ dt T R e_z and dt^2/2 T R e_z, that is T sum_i (dt lambda_v,i + dt^2/2 lambda_p,i)
// d2(R e_z)_i/d(phi, theta)^2. Its positive part (projected onto the PSD cone, so the QP stays
// convex) damps exactly that step and vanishes when the lift is not wanted.
Eigen::Matrix2d tilt_curvature(const NonlinearMpc::State& x, double thrust_mps2,
                               const NonlinearMpc::State& lambda_next, double dt) {
  const double cf = std::cos(x(Dyn::kRoll)), sf = std::sin(x(Dyn::kRoll));
  const double ct = std::cos(x(Dyn::kPitch)), st = std::sin(x(Dyn::kPitch));
  const double cp = std::cos(x(Dyn::kYaw)), sp = std::sin(x(Dyn::kYaw));
  // z = R e_z = (cp st cf + sp sf, sp st cf - cp sf, ct cf); Hessians in (phi, theta).
  const Vec3 z(cp * st * cf + sp * sf, sp * st * cf - cp * sf, ct * cf);
  const Vec3 d_ff = -z;
  const Vec3 d_tt(-cp * st * cf, -sp * st * cf, -ct * cf);
  const Vec3 d_ft(-cp * ct * sf, -sp * ct * sf, st * sf);
  const Vec3 c = dt * lambda_next.segment<3>(Dyn::kVelocity) +
                 (0.5 * dt * dt) * lambda_next.segment<3>(Dyn::kPosition);
  Eigen::Matrix2d h;
  h << c.dot(d_ff), c.dot(d_ft), c.dot(d_ft), c.dot(d_tt);
  h *= thrust_mps2;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(h, Eigen::ComputeEigenvectors);
  const Eigen::Vector2d clipped = eig.eigenvalues().cwiseMax(0.0);
  return eig.eigenvectors() * clipped.asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace

void NonlinearMpcSettings::validate(const std::string& where) const {
  validate_fields(*this, fields(), where);
}

NonlinearMpcSettings nonlinear_mpc_settings_from(const LinearMpcSettings& lmpc) {
  NonlinearMpcSettings s;
  static_cast<MpcCostSettings&>(s) = lmpc;  // the same cost, as in the paper
  s.qp_max_iterations = lmpc.qp_max_iterations;
  s.qp_tolerance = lmpc.qp_tolerance;
  s.qp_method = lmpc.qp_method;
  s.deadline_us = lmpc.deadline_us;
  return s;
}

NonlinearMpc::NonlinearMpc(const VehicleParams& vehicle, const NonlinearMpcSettings& settings)
    : vehicle_(vehicle),
      settings_(validated(settings)),
      n_(settings.horizon_steps),
      integrator_(settings.integrator, settings.dt_s, settings.integrator_substeps),
      yaw_(yaw_settings(settings, vehicle)),
      r_(settings.r_command.asDiagonal()),
      r_delta_(settings.r_delta_command.asDiagonal()),
      model_(vehicle),
      problem_(settings.horizon_steps, r_, r_delta_),
      qp_(resolve_qp_method(settings.qp_method, settings.horizon_steps, kNmpcRiccatiFrom), problem_,
          qp_settings(settings), /*constant_matrices=*/false) {
  check_vehicle(vehicle_);

  q_hover_.setZero();
  q_hover_.diagonal() << settings_.q_position, settings_.q_velocity, settings_.q_attitude;

  // Terminal weight: the infinite-horizon LQR cost of the hover linearisation (the linear MPC's
  // P), rotated into the body angles at the terminal reference yaw in condense().
  const HoverModel hover = discretize_zoh(hover_model_continuous(vehicle_), settings_.dt_s);
  p_hover_ = mpc_detail::stabilising_dare(hover.a, hover.b, q_hover_, r_, "nmpc").p;

  // Input set U of eq. (7) in the NMPC input (body-frame angles, mass-normalised thrust).
  const double m = vehicle_.mass_kg;
  u_min_ << -vehicle_.limits.roll_max_rad, -vehicle_.limits.pitch_max_rad,
      vehicle_.limits.thrust_min_n / m;
  u_max_ << vehicle_.limits.roll_max_rad, vehicle_.limits.pitch_max_rad,
      vehicle_.limits.thrust_max_n / m;
  // The thrust enters the model linearly (times the attitude), so it needs no trust region.
  step_limit_ << settings_.trust_region_angle_rad, settings_.trust_region_angle_rad,
      std::numeric_limits<double>::infinity();

  q_.assign(static_cast<std::size_t>(n_) + 1, StateMatrix::Zero());
  for (int k = 1; k < n_; ++k) q_[static_cast<std::size_t>(k)] = rotate_weight(q_hover_, 0.0);
  q_[static_cast<std::size_t>(n_)] = rotate_weight(p_hover_, 0.0);
  xs_ = StateTrajectory::Zero(kNx, n_ + 1);
  us_ = InputTrajectory::Zero(kNu, n_);
  x_ref_ = StateTrajectory::Zero(kNx, n_ + 1);
  u_ref_ = InputTrajectory::Zero(kNu, n_);
  dx_ = StateTrajectory::Zero(kNx, n_ + 1);
  xs_trial_ = StateTrajectory::Zero(kNx, n_ + 1);
  soc_ = StateTrajectory::Zero(kNx, n_ + 1);
  us_trial_ = InputTrajectory::Zero(kNu, n_);
  tilt_.assign(static_cast<std::size_t>(n_) + 1, Eigen::Matrix2d::Zero());
  reset();
}

void NonlinearMpc::reset_qp_warm_start() noexcept { active_qp().reset_warm_start(); }

void NonlinearMpc::reset() noexcept {
  reset_qp_warm_start();
  have_warm_start_ = false;
  have_iterate_ = false;
  prepared_ = false;
  have_prev_input_ = false;
  have_feedback_time_ = false;
  tick_interval_s_ = 0.0;
  u_prev_.setZero();
}

void NonlinearMpc::fill_references(const ReferenceHorizon& ref, const Vec3& external_acceleration,
                                   double yaw0, double yaw_rate) noexcept {
  // Feed-forward as for the linear MPC (eq. 10), but exact for the nonlinear model: the body
  // roll/pitch and the thrust T for which eq. (3b) gives the reference acceleration,
  // T (R e_z - R K R' v) = a_ref + g e_z - F_ext/m =: f0, at the heading the model predicts,
  // psi_k = psi_0 + k dt psi_dot_cmd (eq. 5c with the held yaw-rate command: exact, and equal to
  // the reference yaw once the heading has converged). The linear MPC likewise rotates with the
  // vehicle's own yaw (eq. 6). (x_ref, u_ref) is then an equilibrium of eq. (5) at each node
  // (kSteadyState) or carries eq. (5) from node to node (kTrajectory).
  // With K = diag(kd, kd, 0), R K R' = kd (I - z z') for the body axis z = R e_z, so the balance
  // reads T (1 + kd z.v) z = f0 + T kd v =: w(T): z = w / |w|, and T solves the scalar equation
  // g(T) = T (1 + kd w.v / |w|) - |w| = 0, whose slope g' = 1 + T kd^2 (|v|^2 - (w.v)^2/|w|^2)
  // / |w| is at least 1: Newton converges in a few steps, without trigonometry.
  const double kd = vehicle_.rotor_drag_coefficient;
  const auto& att = vehicle_.attitude_model;
  for (int k = 0; k <= n_; ++k) {
    const ReferencePoint& pt = ref.points[static_cast<std::size_t>(k)];
    const Vec3 f0 = pt.acceleration_mps2 + kGravity * Vec3::UnitZ() - external_acceleration;
    const Vec3& v = pt.velocity_mps;
    double thrust = f0.norm();
    Vec3 w = f0;
    for (int it = 0; it < 30 && kd != 0.0; ++it) {
      w = f0 + thrust * kd * v;
      const double nw = w.norm();
      if (!(nw > 1e-12)) break;
      const double along = w.dot(v) / nw;
      const double g = thrust * (1.0 + kd * along) - nw;
      const double slope = 1.0 + thrust * kd * kd * (v.squaredNorm() - along * along) / nw;
      const double step = g / slope;
      thrust -= step;
      if (std::abs(step) <= 1e-14 * (1.0 + thrust)) break;
    }
    if (kd != 0.0) w = f0 + thrust * kd * v;
    const double yaw = yaw0 + k * settings_.dt_s * yaw_rate;
    const double cy = std::cos(yaw), sy = std::sin(yaw);
    const double fxh = cy * w.x() + sy * w.y();  // body z direction in the heading frame
    const double fyh = -sy * w.x() + cy * w.y();
    const double theta = std::atan2(fxh, w.z());
    const double phi = std::atan2(-fyh, std::hypot(fxh, w.z()));
    auto x = x_ref_.col(k);
    x.segment<3>(Dyn::kPosition) = pt.position_m;
    x.segment<3>(Dyn::kVelocity) = pt.velocity_mps;
    x(Dyn::kRoll) = phi;
    x(Dyn::kPitch) = theta;
    x(Dyn::kYaw) = yaw;  // not penalised
    if (k < n_) u_ref_(Dyn::kThrust, k) = thrust;
  }
  mpc_detail::fill_attitude_input_reference(settings_.input_reference, att, settings_.dt_s, n_,
                                            x_ref_, Dyn::kRoll, Dyn::kPitch, &u_ref_,
                                            Dyn::kRollCommand, Dyn::kPitchCommand);
}

void NonlinearMpc::initialise_iterate(const State& x0) noexcept {
  // Cold start: the feed-forward inputs (clamped to U) simulated from x0 (zero defects).
  xs_.col(0) = x0;
  bool ok = true;
  for (int k = 0; k < n_; ++k) {
    us_.col(k) = u_ref_.col(k).cwiseMax(u_min_).cwiseMin(u_max_);
    State xn;
    if (ok) ok = integrator_.integrate(model_, xs_.col(k), us_.col(k), &xn);
    xs_.col(k + 1) = ok ? xn : x0;
  }
  if (!ok) {
    for (int k = 0; k <= n_; ++k) xs_.col(k) = x0;
  }
  reset_qp_warm_start();
  have_warm_start_ = false;
  have_iterate_ = true;
  prepared_ = false;
}

void NonlinearMpc::shift_iterate(double steps) noexcept {
  // Warm start by shifting (RTI): node k takes the previous plan at k + steps, linearly
  // interpolated between nodes (the controller runs faster than the shooting grid); past the
  // end the last node and input are held. In place: sources are never behind their targets.
  if (!(steps > 0.0)) return;
  for (int k = 0; k <= n_; ++k) {
    const double src = k + steps;
    const int i0 = std::min(static_cast<int>(std::floor(src)), n_);
    const double a = std::min(src - i0, 1.0);
    const int i1 = std::min(i0 + 1, n_);
    xs_.col(k) = (1.0 - a) * xs_.col(i0) + a * xs_.col(i1);
    if (k < n_) {
      const int j0 = std::min(i0, n_ - 1);
      const int j1 = std::min(i1, n_ - 1);
      us_.col(k) = (1.0 - a) * us_.col(j0) + a * us_.col(j1);
    }
  }
  const int whole = static_cast<int>(std::floor(steps + 0.5));
  if (whole > 0) {
    active_qp().shift_warm_start(kNu, std::min(whole, n_));
  }
}

bool NonlinearMpc::linearise() noexcept {
  // Multiple shooting: x_k+1 = F(x_k, u_k) on every interval with A_k, B_k and the defects.
  for (int k = 0; k < n_; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    State xn;
    if (!integrator_.integrate(model_, xs_.col(k), us_.col(k), &xn, &problem_.a[ku],
                               &problem_.b[ku])) {
      return false;
    }
    problem_.c.col(k) = xn - xs_.col(k + 1);
  }
  return true;
}

bool NonlinearMpc::fill_stage_matrices() noexcept {
  // Stage weights: the linear MPC's heading-free attitude weight rotated into the body angles
  // at the predicted heading (eq. 6), which the yaw dynamics (eq. 5c) fix independently of u.
  for (int k = 1; k < n_; ++k) {
    q_[static_cast<std::size_t>(k)] = rotate_weight(q_hover_, xs_(Dyn::kYaw, k));
  }
  q_[static_cast<std::size_t>(n_)] = rotate_weight(p_hover_, xs_(Dyn::kYaw, n_));
  // The QP's state Hessian blocks: Q_k plus the tilt curvature T_k (tilt_curvature above) with
  // the costates of the current iterate, lambda_N = P e_N, lambda_k = Q_k e_k + A_k' lambda_k+1
  // (the stage matrices A_k, B_k are the linearisation's, in place). Then the QP is prepared:
  // condensed and factorised, or the Riccati matrix recursion for the warm start's working set
  // (the feedback then usually needs only the vector pass).
  // The 9 x 9 products are lazy (coefficient-based): Eigen sends a 9-state product to its
  // general matrix-vector kernel, whose call costs more than the product at this size.
  State e = xs_.col(n_) - x_ref_.col(n_);
  State lam;
  lam.noalias() = q_[static_cast<std::size_t>(n_)].lazyProduct(e);
  State tmp;
  problem_.q[static_cast<std::size_t>(n_)] = q_[static_cast<std::size_t>(n_)];
  for (int k = n_ - 1; k >= 1; --k) {
    const auto ku = static_cast<std::size_t>(k);
    tilt_[ku] = tilt_curvature(xs_.col(k), us_(Dyn::kThrust, k), lam, settings_.dt_s);
    problem_.q[ku] = q_[ku];
    problem_.q[ku].block<2, 2>(Dyn::kRoll, Dyn::kRoll) += tilt_[ku];
    tmp.noalias() = problem_.a[ku].transpose().lazyProduct(lam);
    e = xs_.col(k) - x_ref_.col(k);
    lam = tmp;
    lam.noalias() += q_[ku].lazyProduct(e);
  }
  return qp_.prepare(problem_);
}

bool NonlinearMpc::prepare_now() noexcept {
  prepared_ = linearise() && fill_stage_matrices();
  return prepared_;
}

bool NonlinearMpc::prepare(double expected_elapsed_s) noexcept {
  const auto t0 = Clock::now();
  bool ok = false;
  if (have_iterate_ && std::isfinite(expected_elapsed_s) && expected_elapsed_s >= 0.0) {
    shift_iterate(expected_elapsed_s / settings_.dt_s);
    iterate_time_s_ += expected_elapsed_s;
    ok = prepare_now();
  }
  last_prepare_us_ = elapsed_us(t0);
  return ok;
}

bool NonlinearMpc::prepare() noexcept { return prepare(tick_interval_s_); }

bool NonlinearMpc::solve_qp(const State& x0, bool warm, ControllerOutput* out) noexcept {
  // The stage vectors for the new x0 and reference: dx_0 = x0 - x_bar_0, the same cost's linear
  // terms at the iterate, q_k = Q_k (x_k - x_ref,k), r_k = R (u_k - u_ref,k) + the rate terms,
  // and the bounds that keep u + du inside U and the trust region.
  // The state Hessian Q_k + T_k would apply T_k to the free response f_k (from dx_0 and the
  // defects) too, which the Gauss-Newton model with the curvature on the input-driven part of the
  // step does not: q_k loses T_k f_k. On (phi, theta), A_k is diagonal (see kNr above), so
  // f_k there costs O(N).
  dx_.col(0) = x0 - xs_.col(0);
  problem_.x0 = dx_.col(0);
  Eigen::Vector2d free_tilt = dx_.col(0).segment<2>(Dyn::kRoll);
  for (int k = 0; k < n_; ++k) {
    Input rk = r_ * (us_.col(k) - u_ref_.col(k));
    const Input prev = k > 0 ? Input(us_.col(k - 1)) : u_prev_used_;
    rk.noalias() += r_delta_ * (us_.col(k) - prev);
    if (k + 1 < n_) rk.noalias() -= r_delta_ * (us_.col(k + 1) - us_.col(k));
    problem_.rl.col(k) = rk;
    // Rounding may leave u a hair outside U: the bounds always admit du = 0.
    problem_.lb.segment<kNu>(kNu * k) = (u_min_ - us_.col(k)).cwiseMax(-step_limit_).cwiseMin(0.0);
    problem_.ub.segment<kNu>(kNu * k) = (u_max_ - us_.col(k)).cwiseMin(step_limit_).cwiseMax(0.0);
    const State e = xs_.col(k + 1) - x_ref_.col(k + 1);
    problem_.ql.col(k + 1).noalias() = q_[static_cast<std::size_t>(k + 1)].lazyProduct(e);
    const StateMatrix& ak = problem_.a[static_cast<std::size_t>(k)];
    free_tilt = Eigen::Vector2d(ak(Dyn::kRoll, Dyn::kRoll) * free_tilt(0),
                                ak(Dyn::kPitch, Dyn::kPitch) * free_tilt(1)) +
                problem_.c.col(k).segment<2>(Dyn::kRoll);
    problem_.ql.col(k + 1).segment<2>(Dyn::kRoll).noalias() -=
        tilt_[static_cast<std::size_t>(k + 1)] * free_tilt;
  }
  QpStatus status = qp_.solve(problem_, warm);
  if (force_qp_failure_) status = QpStatus::kNumericalFailure;
  last_qp_status_ = status;
  out->info.iterations += qp_info().iterations;
  out->info.kkt_residual = qp_info().kkt_residual;
  const Eigen::VectorXd& du = qp_solution();
  if ((status != QpStatus::kOptimal && status != QpStatus::kIterationLimit) || !du.allFinite()) {
    return false;
  }
  if (status == QpStatus::kIterationLimit) out->status = ControllerStatus::kIterationLimit;
  if (qp_info().deadline_reached) out->status = ControllerStatus::kDeadline;

  // SQP step: dx_k+1 = A_k dx_k + B_k du_k + c_k from dx_0 = x0 - x_bar_0.
  dx_ = qp_.states(problem_);
  // The real-time iteration takes the full step; the converged mode globalises it.
  const double alpha = settings_.sqp_converge ? line_search(x0) : 1.0;
  // The convergence measure is the full step (a short line-search step is no convergence).
  double step = 0.0;
  for (int k = 0; k <= n_; ++k) {
    step = std::max(step, dx_.col(k).lpNorm<Eigen::Infinity>());
    xs_.col(k) += alpha * dx_.col(k);
    if (k < n_) {
      const Input duk = du.segment<kNu>(kNu * k);
      step = std::max(step, duk.lpNorm<Eigen::Infinity>());
      us_.col(k) = (us_.col(k) + alpha * duk).cwiseMax(u_min_).cwiseMin(u_max_);
    }
  }
  last_step_norm_ = step;
  return xs_.allFinite() && us_.allFinite();
}

double NonlinearMpc::merit(const StateTrajectory& xs, const InputTrajectory& us, const State& x0,
                           double mu) noexcept {
  // l1 merit function: cost + mu (|x_0 - x0|_1 + sum_k |F(x_k, u_k) - x_k+1|_1).
  double cost = 0.0;
  double violation = (xs.col(0) - x0).lpNorm<1>();
  for (int k = 0; k < n_; ++k) {
    State xn;
    if (!integrator_.integrate(model_, xs.col(k), us.col(k), &xn)) {
      return std::numeric_limits<double>::infinity();
    }
    violation += (xn - xs.col(k + 1)).lpNorm<1>();
    const State e = xs.col(k + 1) - x_ref_.col(k + 1);
    cost += 0.5 * e.dot(q_[static_cast<std::size_t>(k + 1)] * e);
    const Input eu = us.col(k) - u_ref_.col(k);
    cost += 0.5 * eu.dot(r_ * eu);
    const Input du = us.col(k) - (k > 0 ? Input(us.col(k - 1)) : u_prev_used_);
    cost += 0.5 * du.dot(r_delta_ * du);
  }
  return cost + mu * violation;
}

double NonlinearMpc::line_search(const State& x0) noexcept {
  // Armijo backtracking on the l1 merit function with the penalty above the largest costate of
  // the QP solution (its dynamics multipliers), so the Gauss-Newton step is a descent direction.
  const Eigen::VectorXd& du = qp_solution();
  State lam = q_[static_cast<std::size_t>(n_)] * (xs_.col(n_) + dx_.col(n_) - x_ref_.col(n_));
  double lam_max = lam.lpNorm<Eigen::Infinity>();
  for (int k = n_ - 1; k >= 1; --k) {
    const State e = xs_.col(k) + dx_.col(k) - x_ref_.col(k);
    const State next = problem_.a[static_cast<std::size_t>(k)].transpose() * lam;
    lam = next + q_[static_cast<std::size_t>(k)] * e;
    lam_max = std::max(lam_max, lam.lpNorm<Eigen::Infinity>());
  }
  merit_penalty_ = std::max(merit_penalty_, 2.0 * lam_max + 1.0);
  const double mu = merit_penalty_;
  // Directional derivative of the merit along the step: grad J . d - mu * violation.
  double slope = 0.0;
  double violation = (xs_.col(0) - x0).lpNorm<1>();
  for (int k = 0; k < n_; ++k) {
    violation += problem_.c.col(k).lpNorm<1>();
    const State e = xs_.col(k + 1) - x_ref_.col(k + 1);
    slope += e.dot(q_[static_cast<std::size_t>(k + 1)] * dx_.col(k + 1));
    const Input duk = du.segment<kNu>(kNu * k);
    slope += (us_.col(k) - u_ref_.col(k)).dot(r_ * duk);
    const Input prev = k > 0 ? Input(us_.col(k - 1)) : u_prev_used_;
    const Input dprev = k > 0 ? Input(du.segment<kNu>(kNu * (k - 1))) : Input::Zero();
    slope += (us_.col(k) - prev).dot(r_delta_ * (duk - dprev));
  }
  slope -= mu * violation;
  const double m0 = merit(xs_, us_, x0, mu);
  // Rounding allowance: near the solution the predicted decrease falls below the merit's own
  // rounding (about 1e-13 of it), and a strict test would reject every step there.
  const double slack = 1e-13 * (1.0 + std::abs(m0));
  const double armijo = 1e-4 * std::min(slope, 0.0);
  // Full step, then (Maratos effect: the l1 merit can reject a good full step because the
  // defects grow to second order) a second-order correction of the states with the inputs kept:
  // the trial's states re-simulated from x0 through its inputs, x'_k+1 = F(x'_k, u_k + du_k),
  // which removes its defects (those of the linearised step are second order in the step).
  // Only then backtracking.
  for (int k = 0; k <= n_; ++k) {
    xs_trial_.col(k) = xs_.col(k) + dx_.col(k);
    if (k < n_) {
      us_trial_.col(k) = (us_.col(k) + du.segment<kNu>(kNu * k)).cwiseMax(u_min_).cwiseMin(u_max_);
    }
  }
  if (merit(xs_trial_, us_trial_, x0, mu) <= m0 + armijo + slack) return 1.0;
  {
    bool ok = true;
    for (int k = 0; k < n_ && ok; ++k) {
      State xn;
      ok = integrator_.integrate(model_, xs_trial_.col(k), us_trial_.col(k), &xn);
      soc_.col(k + 1) = xn - xs_trial_.col(k + 1);
      xs_trial_.col(k + 1) = xn;
    }
    if (ok && xs_trial_.allFinite() && merit(xs_trial_, us_trial_, x0, mu) <= m0 + armijo + slack) {
      soc_.col(0).setZero();
      dx_ += soc_;
      return 1.0;
    }
  }
  double alpha = 0.5;
  for (int it = 0; it < 30; ++it) {
    for (int k = 0; k <= n_; ++k) {
      xs_trial_.col(k) = xs_.col(k) + alpha * dx_.col(k);
      if (k < n_) {
        us_trial_.col(k) =
            (us_.col(k) + alpha * du.segment<kNu>(kNu * k)).cwiseMax(u_min_).cwiseMin(u_max_);
      }
    }
    if (merit(xs_trial_, us_trial_, x0, mu) <= m0 + alpha * armijo + slack) break;
    alpha *= 0.5;
  }
  return alpha;
}

bool NonlinearMpc::iterate_valid() const noexcept {
  if (!have_iterate_ || !xs_.allFinite() || !us_.allFinite()) return false;
  for (int k = 0; k < n_; ++k) {
    for (int i = 0; i < kNu; ++i) {
      if (!(us_(i, k) >= u_min_[i] - 1e-9 && us_(i, k) <= u_max_[i] + 1e-9)) return false;
    }
  }
  return true;
}

void NonlinearMpc::compose_command(const Input& u, double yaw_rate,
                                   ControllerOutput* out) const noexcept {
  const auto& lim = vehicle_.limits;
  bool saturated = false;
  auto clamp = [&saturated](double v, double lo, double hi) {
    const double c = std::clamp(v, lo, hi);
    if (!(c == v)) saturated = true;
    return std::isfinite(c) ? c : 0.5 * (lo + hi);
  };
  // The NMPC input is already the body-frame command (no eq. 6 rotation, no eq. 9
  // compensation: the model carries the full attitude); T is mass-normalised.
  out->command.roll_rad = clamp(u(Dyn::kRollCommand), -lim.roll_max_rad, lim.roll_max_rad);
  out->command.pitch_rad = clamp(u(Dyn::kPitchCommand), -lim.pitch_max_rad, lim.pitch_max_rad);
  out->command.thrust_n =
      clamp(vehicle_.mass_kg * u(Dyn::kThrust), lim.thrust_min_n, lim.thrust_max_n);
  // Bounds active in the first stage count as saturation too (the QP clamped the command).
  for (int i = 0; i < kNu; ++i) {
    if (u(i) <= u_min_[i] + 1e-9 || u(i) >= u_max_[i] - 1e-9) saturated = true;
  }
  out->command.yaw_rate_radps = std::isfinite(yaw_rate) ? yaw_rate : 0.0;
  out->saturated = out->saturated || saturated;
}

void NonlinearMpc::fallback(ControllerStatus status, double yaw_rate,
                            ControllerOutput* out) noexcept {
  // Keep the (shifted) previous plan's first input if the plan is still valid, else hover; then
  // reinitialise so the next tick starts cold.
  out->status = status;
  Input u;
  if (iterate_valid()) {
    u = us_.col(0);
  } else {
    u << 0.0, 0.0, kGravity;
    u = u.cwiseMax(u_min_).cwiseMin(u_max_);
    yaw_rate = 0.0;
  }
  compose_command(u, yaw_rate, out);
  u_prev_ = u;
  have_prev_input_ = true;
  reset_qp_warm_start();
  have_warm_start_ = false;
  have_iterate_ = false;
  prepared_ = false;
}

ControllerOutput NonlinearMpc::feedback(const ControllerInput& input) noexcept {
  const auto t_start = Clock::now();
  ControllerOutput out;
  out.info.iterations = 0;
  last_sqp_iterations_ = 0;
  auto stamp = [&out, t_start]() {
    const double us = elapsed_us(t_start);
    out.info.solve_time_us = us;
    out.info.feedback_time_us = us;
  };

  const ReferenceHorizon* ref = input.reference;
  bool ok = is_finite(input.state) && input.external_force_n.allFinite() && ref != nullptr &&
            ref->steps() >= n_;
  for (int k = 0; ok && k <= n_; ++k) ok = finite_point(ref->points[static_cast<std::size_t>(k)]);
  const EulerAngles e = euler_from_quaternion(input.state.attitude);
  double yaw_rate = 0.0;
  bool yaw_sat = false;
  if (ok)
    yaw_rate = yaw_.command(e.yaw_rad, ref->now().yaw_rad, ref->now().yaw_rate_radps, &yaw_sat);
  if (!ok) {
    fallback(ControllerStatus::kInvalidInput, 0.0, &out);
    stamp();
    return out;
  }
  out.saturated = yaw_sat;

  const double t = input.state.time_s;
  if (have_feedback_time_) {
    const double dt = t - last_feedback_time_s_;
    if (std::isfinite(dt) && dt >= 0.0 && dt < settings_.dt_s * n_) tick_interval_s_ = dt;
  }
  last_feedback_time_s_ = t;
  have_feedback_time_ = true;

  const Vec3 a_ext = input.external_force_n / vehicle_.mass_kg;

  State x0;
  x0.segment<3>(Dyn::kPosition) = input.state.position_m;
  x0.segment<3>(Dyn::kVelocity) = input.state.velocity_mps;
  x0(Dyn::kRoll) = e.roll_rad;
  x0(Dyn::kPitch) = e.pitch_rad;
  // The model's yaw is continuous: unwrap the measurement next to the plan's.
  x0(Dyn::kYaw) =
      have_iterate_ ? xs_(Dyn::kYaw, 0) + wrap_angle(e.yaw_rad - xs_(Dyn::kYaw, 0)) : e.yaw_rad;
  fill_references(*ref, a_ext, x0(Dyn::kYaw), yaw_rate);
  u_prev_used_ = have_prev_input_ ? u_prev_ : Input(u_ref_.col(0));

  // Parameters held over the horizon (eq. 3b F_ext/m, eq. 5c yaw rate); a preparation made
  // before this tick used the previous ones (the RTI's one-tick lag), the next uses these.
  auto set_parameters = [this, &a_ext, yaw_rate]() {
    model_.set_external_acceleration(a_ext);
    model_.set_yaw_rate(yaw_rate);
  };
  if (have_iterate_ && !iterate_valid()) have_iterate_ = false;
  if (have_iterate_) {
    const double mismatch = t - iterate_time_s_;
    if (!std::isfinite(mismatch) || mismatch < -0.5 * settings_.dt_s) {
      have_iterate_ = false;  // time went backwards: start over
    } else if (mismatch > 0.5 * settings_.dt_s) {
      shift_iterate(mismatch / settings_.dt_s);  // late tick: shift now and re-linearise
      prepared_ = false;
    }
  }
  if (!have_iterate_) {
    set_parameters();
    initialise_iterate(x0);
  }
  iterate_time_s_ = t;

  const int max_iter = settings_.sqp_iterations;
  bool solved = false;
  merit_penalty_ = 0.0;
  // Time budget: the QP stops at its deadline; no new SQP iteration starts after it.
  Clock::time_point deadline;
  const bool has_deadline = mpc_detail::tick_deadline(settings_, t_start, &deadline);
  if (has_deadline) {
    // In update() the budget covers the preparation that follows the feedback too: the feedback
    // gets what is left after the last measured preparation time.
    deadline -= std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double, std::micro>(preparation_reserve_us_));
    active_qp().set_deadline(deadline);
  } else {
    active_qp().clear_deadline();
  }
  for (int it = 0; it < max_iter; ++it) {
    if (it > 0 && has_deadline && Clock::now() >= deadline) {
      out.status = ControllerStatus::kDeadline;
      break;
    }
    if (it > 0 || !prepared_) {
      set_parameters();
      if (!prepare_now()) break;
    }
    const bool warm = have_warm_start_;
    solved = solve_qp(x0, warm, &out);
    prepared_ = false;
    ++last_sqp_iterations_;
    if (!solved) break;
    have_warm_start_ = true;
    if (settings_.sqp_converge && last_step_norm_ < settings_.sqp_step_tolerance) break;
  }
  // The converged mode says so when the cap, not the tolerance, ended the iteration.
  if (solved && settings_.sqp_converge && last_step_norm_ >= settings_.sqp_step_tolerance &&
      out.status == ControllerStatus::kOk) {
    out.status = ControllerStatus::kIterationLimit;
  }
  set_parameters();
  if (!solved) {
    fallback(ControllerStatus::kSolverFailed, yaw_rate, &out);
    stamp();
    return out;
  }
  const Input u0 = us_.col(0);
  compose_command(u0, yaw_rate, &out);
  u_prev_ = u0;
  have_prev_input_ = true;
  stamp();
  return out;
}

ControllerOutput NonlinearMpc::update(const ControllerInput& input) noexcept {
  const auto t_start = Clock::now();
  preparation_reserve_us_ = settings_.deadline_us ? last_prepare_us_ : 0.0;
  ControllerOutput out = feedback(input);
  preparation_reserve_us_ = 0.0;
  if (have_iterate_) prepare();
  out.info.solve_time_us = elapsed_us(t_start);
  return out;
}

}  // namespace mavmpc
