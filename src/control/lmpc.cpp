#include "mavmpc/control/lmpc.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "control/mpc_common.hpp"
#include "mavmpc/control/tilt_coordinates.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/model/command_limits.hpp"

namespace mavmpc {
namespace {

using mpc_detail::finite_point;
using mpc_detail::qp_settings;
using mpc_detail::validated;
using mpc_detail::yaw_settings;

void check_vehicle(const VehicleParams& v) { mpc_detail::check_vehicle(v, "lmpc vehicle"); }

using namespace hover_index;

// With TiltModel::kTangent: the tilt-coordinate command whose angle command is the limit,
// tan(k limit) / k (angle_command_from_tilt); steady tilts beyond 80 degrees are not planned.
double tilt_bound(double angle_limit_rad, double gain) {
  return std::tan(std::min(gain * angle_limit_rad, 80.0 * kPi / 180.0)) / gain;
}

}  // namespace

const char* to_string(TiltModel m) { return enum_name(kTiltModelNames, m); }

void LinearMpcSettings::validate(const std::string& where) const {
  validate_fields(*this, fields(), where);
}

LinearMpc::LinearMpc(const VehicleParams& vehicle, const LinearMpcSettings& settings)
    : vehicle_(vehicle),
      settings_(validated(settings)),
      n_(settings.horizon_steps),
      model_(discretize_zoh(hover_model_continuous(vehicle), settings.dt_s)),
      r_(settings.r_command.asDiagonal()),
      r_delta_(settings.r_delta_command.asDiagonal()),
      yaw_(yaw_settings(settings, vehicle)),
      problem_(settings.horizon_steps, r_, r_delta_),
      qp_(resolve_qp_method(settings.qp_method, settings.horizon_steps, kLmpcRiccatiFrom), problem_,
          qp_settings(settings), /*constant_matrices=*/true) {
  check_vehicle(vehicle_);
  constexpr int nx = kHoverStateSize;
  constexpr int nu = kHoverInputSize;

  q_.setZero();
  q_.diagonal() << settings_.q_position, settings_.q_velocity, settings_.q_attitude;

  // Terminal weight: infinite-horizon cost of the unconstrained LQR (DARE).
  const DareResult dare = mpc_detail::stabilising_dare(model_.a, model_.b, q_, r_, "lmpc");
  p_ = dare.p;
  k_ = dare.k;

  // eq. (7) input set U in the heading-free frame; thrust as mass-normalised deviation.
  // With kTangent the attitude rows are tilt coordinates: the bound is the limit's.
  const double m = vehicle_.mass_kg;
  const auto& att = vehicle_.attitude_model;
  const bool tangent = settings_.tilt_model == TiltModel::kTangent;
  const double roll_max = tangent ? tilt_bound(vehicle_.limits.roll_max_rad, att.roll_gain)
                                  : vehicle_.limits.roll_max_rad;
  const double pitch_max = tangent ? tilt_bound(vehicle_.limits.pitch_max_rad, att.pitch_gain)
                                   : vehicle_.limits.pitch_max_rad;
  u_min_ << -roll_max, -pitch_max, vehicle_.limits.thrust_min_n / m - kGravity;
  u_max_ << roll_max, pitch_max, vehicle_.limits.thrust_max_n / m - kGravity;
  // The stage-wise QP's matrices (time invariant): x_k+1 = A x_k + B u_k + B_d F (the
  // disturbance held constant), stage weight Q (k < N) and P (k = N); its vectors each tick.
  for (int k = 0; k < n_; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    problem_.a[ku] = model_.a;
    problem_.b[ku] = model_.b;
    problem_.q[ku + 1] = k + 1 < n_ ? q_ : p_;
    problem_.lb.segment<nu>(nu * k) = u_min_;
    problem_.ub.segment<nu>(nu * k) = u_max_;
  }
  if (!qp_.prepare(problem_)) {
    throw ConfigError("lmpc: the QP's Hessian is not positive definite (check r_command)");
  }
  x_ref_ = StateTrajectory::Zero(nx, n_ + 1);
  u_ref_ = InputTrajectory::Zero(nu, n_);
  reset();
}

void LinearMpc::fill_stage_vectors(const Vec3& force_n) noexcept {
  // Linear terms: q_k = -Q_k x_ref,k, r_k = -R u_ref,k, and the rate weight's -R_delta u_-1 on
  // the first input (u_-1 = 0 in StageQp's convention); c_k the constant disturbance B_d F.
  const HoverStateVector dist = model_.b_d * force_n;
  problem_.x0 = x0_;
  for (int k = 0; k < n_; ++k) problem_.c.col(k) = dist;
  // Q is diagonal: its products cost N nx, not N nx^2 (the same values); P is dense.
  const HoverStateVector q_diag = q_.diagonal();
  for (int k = 1; k < n_; ++k) problem_.ql.col(k) = -(q_diag.cwiseProduct(x_ref_.col(k)));
  problem_.ql.col(n_).noalias() = -(p_ * x_ref_.col(n_));
  for (int k = 0; k < n_; ++k) problem_.rl.col(k).noalias() = -(r_ * u_ref_.col(k));
  problem_.rl.col(0).noalias() -= r_delta_ * u_prev_used_;
}

void LinearMpc::reset() noexcept {
  active_qp().reset_warm_start();
  have_warm_start_ = false;
  have_prev_input_ = false;
  warm_start_time_s_ = 0.0;
  u_prev_.setZero();
}

void LinearMpc::fill_references(const ReferenceHorizon& ref, const Vec3& force_n) noexcept {
  // eq. (10) in the heading-free frame (the model's frame) plus the drag and disturbance terms of
  // eq. (8), so (x_ref, u_ref) is an equilibrium of the prediction model at each node and
  // tracking is offset free for a correct F_ext estimate (with input_reference kTrajectory the
  // attitude commands instead carry eq. 5 from node to node).
  const double g = kGravity;
  const double drag = vehicle_.rotor_drag_coefficient * g;
  const Vec3 d = force_n / vehicle_.mass_kg;
  const auto& att = vehicle_.attitude_model;
  for (int k = 0; k <= n_; ++k) {
    const ReferencePoint& pt = ref.points[static_cast<std::size_t>(k)];
    const Vec3 acc = pt.acceleration_mps2 +
                     Vec3(drag * pt.velocity_mps.x(), drag * pt.velocity_mps.y(), 0.0) - d;
    const double theta_i = acc.x() / g;
    const double phi_i = -acc.y() / g;
    auto x = x_ref_.col(k);
    x.segment<3>(kPx) = pt.position_m;
    x.segment<3>(kVx) = pt.velocity_mps;
    x(kRoll) = phi_i;
    x(kPitch) = theta_i;
    if (k < n_) u_ref_(kThrust, k) = acc.z();
  }
  mpc_detail::fill_attitude_input_reference(settings_.input_reference, att, settings_.dt_s, n_,
                                            x_ref_, kRoll, kPitch, &u_ref_, kRollCmd, kPitchCmd);
}

HoverInputVector LinearMpc::lqr_input() const noexcept {
  HoverInputVector u = u_ref_.col(0);
  u.noalias() -= k_ * (x0_ - x_ref_.col(0));
  return u;
}

HoverInputVector LinearMpc::clamp_input(const HoverInputVector& u, bool* clamped) const noexcept {
  HoverInputVector c = u.cwiseMax(u_min_).cwiseMin(u_max_);
  if (clamped != nullptr) *clamped = (c.array() != u.array()).any();
  return c;
}

void LinearMpc::compose_command(const HoverInputVector& u, double roll, double pitch, double yaw,
                                const ReferencePoint& ref_now,
                                ControllerOutput* out) const noexcept {
  const auto& lim = vehicle_.limits;
  bool saturated = false;
  auto clamp = [&saturated](double v, double lo, double hi) {
    const double c = std::clamp(v, lo, hi);
    if (c != v) saturated = true;
    return c;
  };
  // eq. (6): heading-free attitude command into the body frame.
  const double cy = std::cos(yaw);
  const double sy = std::sin(yaw);
  double roll_cmd = cy * u(kRollCmd) + sy * u(kPitchCmd);
  double pitch_cmd = -sy * u(kRollCmd) + cy * u(kPitchCmd);
  if (settings_.tilt_model == TiltModel::kTangent) {
    // Planned tilt coordinates to the angle command with that steady state (eq. 5).
    const auto& att = vehicle_.attitude_model;
    const double scale = kGravity / std::max(kGravity + u(kThrust), 0.1 * kGravity);
    angle_command_from_tilt({scale * roll_cmd, scale * pitch_cmd}, att.roll_gain, att.pitch_gain,
                            roll, pitch, &roll_cmd, &pitch_cmd);
  }
  out->command.roll_rad = clamp(roll_cmd, -lim.roll_max_rad, lim.roll_max_rad);
  out->command.pitch_rad = clamp(pitch_cmd, -lim.pitch_max_rad, lim.pitch_max_rad);
  // eq. (9): thrust compensation with the measured attitude, whose angles are limited to the
  // command limits so the division stays well conditioned; then newtons and the thrust box.
  const double thrust =
      tilt_compensated_thrust_n(vehicle_.mass_kg * (u(kThrust) + kGravity), roll, pitch, lim);
  out->command.thrust_n = clamp(thrust, lim.thrust_min_n, lim.thrust_max_n);
  bool yaw_sat = false;
  out->command.yaw_rate_radps =
      yaw_.command(yaw, ref_now.yaw_rad, ref_now.yaw_rate_radps, &yaw_sat);
  out->saturated = out->saturated || saturated || yaw_sat;
}

ControllerOutput LinearMpc::update(const ControllerInput& input) noexcept {
  using Clock = std::chrono::steady_clock;
  const auto t_start = Clock::now();
  ControllerOutput out;
  auto stamp = [&out, t_start]() {
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - t_start).count();
    out.info.solve_time_us = us;
    out.info.feedback_time_us = us;
  };

  const ReferenceHorizon* ref = input.reference;
  const bool state_ok = is_finite(input.state);
  const bool ref_shape_ok = ref != nullptr && ref->steps() >= n_;
  const bool ref_now_ok = ref_shape_ok && finite_point(ref->now());
  if (!state_ok || !ref_now_ok) {
    // Nothing trustworthy to feed back on: level attitude at hover thrust.
    out.status = ControllerStatus::kInvalidInput;
    out.command = hover_command(vehicle_);
    reset();
    stamp();
    return out;
  }
  bool ref_ok = true;
  for (int k = 0; k <= n_; ++k)
    ref_ok = ref_ok && finite_point(ref->points[static_cast<std::size_t>(k)]);
  const bool force_ok = input.external_force_n.allFinite();
  const Vec3 force = force_ok ? input.external_force_n : Vec3::Zero();

  const EulerAngles e = euler_from_quaternion(input.state.attitude);
  const double cy = std::cos(e.yaw_rad);
  const double sy = std::sin(e.yaw_rad);
  // Inverse of eq. (6): body roll/pitch (or their tilt coordinates) to the heading-free frame.
  x0_.segment<3>(kPx) = input.state.position_m;
  x0_.segment<3>(kVx) = input.state.velocity_mps;
  TiltCoordinates tilt{e.roll_rad, e.pitch_rad};
  if (settings_.tilt_model == TiltModel::kTangent) {
    tilt = tilt_from_angles(e.roll_rad, e.pitch_rad);
    const double scale =
        have_prev_input_ ? std::max(kGravity + u_prev_(kThrust), 0.1 * kGravity) / kGravity : 1.0;
    tilt.p *= scale;
    tilt.q *= scale;
  }
  x0_(kRoll) = cy * tilt.p - sy * tilt.q;
  x0_(kPitch) = sy * tilt.p + cy * tilt.q;

  if (!ref_ok || !force_ok) {
    // Reference beyond now or the force estimate is bad: LQR about the current reference point
    // (horizon of one point), without the disturbance if that is the bad part.
    const double drag = vehicle_.rotor_drag_coefficient * kGravity;
    const ReferencePoint& pt = ref->now();
    const Vec3 acc = pt.acceleration_mps2 +
                     Vec3(drag * pt.velocity_mps.x(), drag * pt.velocity_mps.y(), 0.0) -
                     force / vehicle_.mass_kg;
    x_ref_.col(0) << pt.position_m, pt.velocity_mps, -acc.y() / kGravity, acc.x() / kGravity;
    u_ref_.col(0) << x_ref_(kRoll, 0) / vehicle_.attitude_model.roll_gain,
        x_ref_(kPitch, 0) / vehicle_.attitude_model.pitch_gain, acc.z();
    bool clamped = false;
    u_applied_ = clamp_input(lqr_input(), &clamped);
    out.saturated = clamped;
    out.status = ControllerStatus::kInvalidInput;
    compose_command(u_applied_, e.roll_rad, e.pitch_rad, e.yaw_rad, pt, &out);
    u_prev_ = u_applied_;
    have_prev_input_ = true;
    active_qp().reset_warm_start();
    have_warm_start_ = false;
    stamp();
    return out;
  }

  fill_references(*ref, force);
  u_prev_used_ = have_prev_input_ ? u_prev_ : HoverInputVector(u_ref_.col(0));
  fill_stage_vectors(force);

  // Warm start: shift the previous working set by the whole prediction steps elapsed since it
  // was computed (the controller runs faster than the prediction step).
  const double t = input.state.time_s;
  bool warm = have_warm_start_;
  if (warm) {
    const double elapsed = t - warm_start_time_s_;
    if (!(elapsed > -0.5 * settings_.dt_s) || !std::isfinite(elapsed)) {
      warm = false;
    } else {
      const int steps = static_cast<int>(std::floor(elapsed / settings_.dt_s + 0.5));
      if (steps > 0) {
        active_qp().shift_warm_start(kHoverInputSize, std::min(steps, n_));
        warm_start_time_s_ += steps * settings_.dt_s;
      }
    }
  }
  if (!warm) warm_start_time_s_ = t;

  mpc_detail::arm_qp_deadline(settings_, t_start, &active_qp());
  QpStatus status = qp_.solve(problem_, warm);
  if (force_qp_failure_) status = QpStatus::kNumericalFailure;
  last_qp_status_ = status;
  const BoxQpInfo& info = qp_info();
  out.info.iterations = info.iterations;
  out.info.kkt_residual = info.kkt_residual;

  const HoverInputVector u0 = planned_inputs().head<kHoverInputSize>();
  const bool usable = (status == QpStatus::kOptimal || status == QpStatus::kIterationLimit) &&
                      planned_inputs().allFinite();
  if (usable) {
    u_applied_ = u0;
    out.status = status == QpStatus::kOptimal ? ControllerStatus::kOk
                 : info.deadline_reached      ? ControllerStatus::kDeadline
                                              : ControllerStatus::kIterationLimit;
    const auto& ws = active_qp().working_set();
    for (int i = 0; i < kHoverInputSize; ++i) {
      if (ws[static_cast<std::size_t>(i)] != BoundState::kFree) out.saturated = true;
    }
    have_warm_start_ = true;
  } else {
    // LQR law with the same weights (u = u_ref - K (x - x_ref)), clamped to U.
    bool clamped = false;
    u_applied_ = clamp_input(lqr_input(), &clamped);
    out.saturated = clamped;
    out.status = ControllerStatus::kSolverFailed;
    active_qp().reset_warm_start();
    have_warm_start_ = false;
  }
  u_prev_ = u_applied_;
  have_prev_input_ = true;
  compose_command(u_applied_, e.roll_rad, e.pitch_rad, e.yaw_rad, ref->now(), &out);
  stamp();
  return out;
}

}  // namespace mavmpc
