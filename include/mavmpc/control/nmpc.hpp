#pragma once
/// \file Nonlinear model predictive controller of paper §5 (eq. 13-16): multiple shooting over
/// the attitude-loop model of eq. (3a), (3b), (5), Gauss-Newton SQP in the real-time iteration
/// (RTI) form. Each SQP iteration fills one stage-wise QP (StageQp: the linearisation's A_k, B_k,
/// defects c_k, the weights and the bounds on the input step) and StageQpSolver solves it,
/// stage-wise (RiccatiBoxQp, the default) or condensed onto the inputs (CondensedStageQp).
///
/// One control tick = one SQP iteration, split in two phases:
/// - prepare(): shift the previous solution by the expected tick interval, integrate every
///   shooting interval with sensitivities (A_k, B_k, defects c_k) around that guess, condense
///   the Gauss-Newton Hessian H onto the input deviations and factorise it. None of this needs
///   the new state. (On the Riccati path the Riccati matrix recursion replaces the condensing.)
/// - feedback(): embed the new state x0 and reference: a forward pass of the linearised free
///   response and a backward adjoint pass give the condensed gradient (the affine map from the
///   initial-state deviation x0 - x_bar_0 and the reference to g, evaluated in O(N nx^2)), the
///   warm-started box QP gives the input step, the iterate is updated and u_0 returned.
/// update() (the Controller interface) runs feedback() and then prepare() for the next tick.
///
/// The cost is the linear MPC's (same Q, R, R_delta, terminal P from the hover DARE, same
/// reference and feed-forward), so a comparison isolates the model, as in the paper.

#include <Eigen/Core>
#include <Eigen/StdVector>
#include <optional>
#include <string>
#include <vector>

#include "mavmpc/control/controller.hpp"
#include "mavmpc/control/integrators.hpp"
#include "mavmpc/control/lmpc.hpp"
#include "mavmpc/control/mpc_cost.hpp"
#include "mavmpc/control/yaw_controller.hpp"
#include "mavmpc/model/attitude_loop_model.hpp"
#include "mavmpc/model/vehicle_params.hpp"
#include "mavmpc/qp/qp_method.hpp"
#include "mavmpc/qp/stage_qp.hpp"
#include "mavmpc/qp/stage_qp_solver.hpp"

namespace mavmpc {

/// Settings of the nonlinear MPC: the cost (MpcCostSettings, the linear MPC's type; see
/// nonlinear_mpc_settings_from()) and the method. validate() names the offending field.
struct NonlinearMpcSettings : MpcCostSettings {
  IntegratorType integrator = IntegratorType::kRk4;
  int integrator_substeps = 1;
  int sqp_iterations = 1;  // 1 is the real-time iteration
  /// Iterate each tick until the step norm is below sqp_step_tolerance (at most
  /// sqp_iterations iterations), globalised by an Armijo line search on the l1 merit function:
  /// the fully converged SQP used by tests and comparisons. (The RTI takes full steps.)
  bool sqp_converge = false;
  double sqp_step_tolerance = 1e-10;
  int qp_max_iterations = 100;
  double qp_tolerance = 1e-10;
  /// The QP may move each angle of the linearisation trajectory by at most this much. The
  /// Gauss-Newton model of the thrust direction (cos/sin of the angles) is only locally valid;
  /// with full steps, a real-time iteration far from the reference (vehicle at T_max, tilted,
  /// losing height) extrapolates it across the whole input box and flips the commands between
  /// the box ends every tick. Inactive at a converged solution, so it does not change it.
  double trust_region_angle_rad = 0.3;
  /// auto is the condensed QP for N below kNmpcRiccatiFrom (1: never) and the stage-wise
  /// Riccati QP from there (measured, docs/nmpc.md). Both solve the same QP to the same
  /// tolerance.
  QpMethod qp_method = QpMethod::kAuto;
  /// Once the budget has passed, the QP stops at its next iteration boundary and no further SQP
  /// iteration starts; the iterate so far gives the command, with status kDeadline. The first
  /// QP step always runs, so 0 means "one step". In update() the budget covers the whole tick,
  /// the preparation for the next tick included: the feedback then stops at deadline_us minus
  /// the last measured preparation time (feedback() alone has the whole budget).
  std::optional<double> deadline_us;

  /// The NMPC's own fields (the `nmpc:` section besides the cost's per-controller weights),
  /// declared once (mavmpc/core/setting_fields.hpp).
  static auto method_fields();
  /// The cost's fields and method_fields().
  static auto fields();

  /// Throws ConfigError "<where>: '<field>' = <value>: must be <range>".
  void validate(const std::string& where = "nmpc") const;
};

inline auto NonlinearMpcSettings::method_fields() {
  using S = NonlinearMpcSettings;
  return std::make_tuple(
      choice_setting("integrator", &S::integrator, kIntegratorNames,
                     "integration scheme on each shooting interval"),
      setting("integrator_substeps", &S::integrator_substeps, "-", Range::closed(1, 100),
              "integration steps per shooting interval"),
      setting("sqp_iterations", &S::sqp_iterations, "-", Range::closed(1, 1000),
              "SQP iterations per tick (1: the real-time iteration)"),
      setting("sqp_converge", &S::sqp_converge, "", Range::any(),
              "iterate each tick to sqp_step_tolerance (Armijo line search)"),
      setting("sqp_step_tolerance", &S::sqp_step_tolerance, "-", Range::open_closed(0.0, 1.0),
              "max-norm of the SQP step (x and u)"),
      setting("qp_max_iterations", &S::qp_max_iterations, "-", Range::closed(0, 10000),
              "cap on active-set iterations per QP"),
      setting("qp_tolerance", &S::qp_tolerance, "-", Range::open_closed(0.0, 1e-3),
              "relative multiplier-sign tolerance of the QP"),
      setting("trust_region_angle_rad", &S::trust_region_angle_rad, "rad",
              Range::open_closed(0.0, 3.0),
              "trust region of each SQP iteration on the roll and pitch commands"),
      choice_setting("qp_method", &S::qp_method, kQpMethodNames,
                     "the QP path: auto (Riccati at every N, kNmpcRiccatiFrom = 1), condensed or "
                     "riccati"),
      setting("deadline_us", &S::deadline_us, "us", Range::closed(0, 1e6),
              "optional time budget of the feedback phase (`controller: deadline_us`, both MPCs)")
          .with(kSettingControllerKey));
}

inline auto NonlinearMpcSettings::fields() {
  return std::tuple_cat(MpcCostSettings::fields(), method_fields());
}

/// NMPC settings with the linear MPC's horizon, step, weights, yaw gain and QP options (and the
/// NMPC defaults for everything else), so both controllers minimise the same cost.
NonlinearMpcSettings nonlinear_mpc_settings_from(const LinearMpcSettings& lmpc);

/// Horizon from which qp_method = kAuto picks the Riccati path for the nonlinear MPC: every N.
/// The Riccati path is the faster one at every measured N (10 to 160, docs/nmpc.md), and with its
/// tilt curvature it flies the closed-loop suites (the heavy NEO at the thrust limit included) as
/// the condensed path does; `qp_method: condensed` keeps the dense path.
inline constexpr int kNmpcRiccatiFrom = 1;

/// The products of the condensed back-end with the NMPC's A_k on its reachable states
/// (p, v, phi, theta), skipping what the model makes zero: the position rows are [I, *] (the
/// velocity and the tilt move the position, the position nothing), the velocity rows do not
/// depend on the position, and the roll and pitch responses of eq. (5) are decoupled (A_k
/// diagonal there: exactly for RK4, to rounding for GL4).
struct NmpcTransitionProducts {
  template <class M, int C>
  static void times(const M& a, const Eigen::Matrix<double, 8, C>& g,
                    Eigen::Matrix<double, 8, C>* out) {
    out->template topRows<3>() = g.template topRows<3>();
    out->template topRows<3>().noalias() +=
        a.template block<3, 5>(0, 3).lazyProduct(g.template bottomRows<5>());
    out->template middleRows<3>(3).noalias() =
        a.template block<3, 5>(3, 3).lazyProduct(g.template bottomRows<5>());
    out->row(6) = a(6, 6) * g.row(6);
    out->row(7) = a(7, 7) * g.row(7);
  }
  template <class M, int C>
  static void transpose_times(const M& a, const Eigen::Matrix<double, 8, C>& v,
                              Eigen::Matrix<double, 8, C>* out) {
    out->template topRows<3>() = v.template topRows<3>();
    out->template bottomRows<5>().noalias() =
        a.template block<3, 5>(0, 3).transpose().lazyProduct(v.template topRows<3>());
    out->template bottomRows<5>().noalias() +=
        a.template block<3, 5>(3, 3).transpose().lazyProduct(v.template middleRows<3>(3));
    out->row(6) += a(6, 6) * v.row(6);
    out->row(7) += a(7, 7) * v.row(7);
  }
};
extern template class CondensedStageQp<9, 3, 8, NmpcTransitionProducts>;

/// Nonlinear MPC for trajectory tracking (paper §5) with the real-time iteration.
class NonlinearMpc final : public Controller {
 public:
  static constexpr int kNx = AttitudeLoopDynamics::kStateSize;  ///< 9
  static constexpr int kNu = AttitudeLoopDynamics::kInputSize;  ///< 3
  /// States reachable from the inputs: all but the yaw, which eq. (5c) drives with the held
  /// yaw-rate command. The Riccati path's recursion runs on these (RiccatiBoxQp's NR).
  static constexpr int kNr = kNx - 1;
  using State = AttitudeLoopDynamics::State;
  using Input = AttitudeLoopDynamics::Input;
  using StateMatrix = AttitudeLoopDynamics::StateJacobian;
  using InputMatrix = AttitudeLoopDynamics::InputJacobian;
  using StateTrajectory = Eigen::Matrix<double, kNx, Eigen::Dynamic>;
  using InputTrajectory = Eigen::Matrix<double, kNu, Eigen::Dynamic>;
  static_assert(kNr == 8, "NmpcTransitionProducts: p, v, phi, theta");
  using Qp = StageQpSolver<kNx, kNu, kNr, NmpcTransitionProducts>;

  /// Solves the hover DARE for the terminal weight, sizes the condensed QP and allocates every
  /// buffer. Throws ConfigError on invalid settings or vehicle.
  NonlinearMpc(const VehicleParams& vehicle, const NonlinearMpcSettings& settings);

  std::string name() const override { return "nmpc"; }
  int horizon_steps() const override { return n_; }
  double horizon_dt_s() const override { return settings_.dt_s; }
  /// One tick: feedback(input), then prepare() for the next tick. Needs input.reference with at
  /// least N + 1 points at dt_s. Never allocates or throws.
  ControllerOutput update(const ControllerInput& input) noexcept override;
  /// Forgets the iterate, the warm start and the tick timing (next tick starts cold).
  void reset() noexcept override;

  /// Feedback phase: embeds the state, reference and force of `input`, solves the prepared QP
  /// (running the preparation first if none is pending or the time moved by more than half an
  /// interval from the prepared guess), updates the iterate and returns the command. With
  /// sqp_iterations > 1 it re-linearises and re-solves in a loop. Never allocates.
  ControllerOutput feedback(const ControllerInput& input) noexcept;
  /// Preparation phase for a tick expected expected_elapsed_s after the last feedback: shifts
  /// the iterate by that time, linearises every interval around it and condenses and factorises
  /// the QP Hessian. Never allocates. Returns false if the integration or factorisation failed
  /// (the next feedback then reinitialises).
  bool prepare(double expected_elapsed_s) noexcept;
  /// prepare() with the last observed tick interval (0 before the second tick).
  bool prepare() noexcept;

  // ---- inspection (tests, logging) ----
  const NonlinearMpcSettings& settings() const { return settings_; }
  const VehicleParams& vehicle() const { return vehicle_; }
  /// Model with the parameters (held yaw rate, F_ext/m) of the last linearisation.
  const AttitudeLoopDynamics& model() const { return model_; }
  const ShootingIntegrator& integrator() const { return integrator_; }
  /// Q_x of stage k = 1..N-1 in the NMPC state (heading-free block rotated at the predicted yaw).
  const StateMatrix& stage_state_weight(int k) const { return q_[static_cast<std::size_t>(k)]; }
  /// Terminal weight P on x_N (the hover DARE solution, rotated likewise).
  const StateMatrix& terminal_weight() const { return q_[static_cast<std::size_t>(n_)]; }
  /// P of the 8-state hover model's DARE (heading-free), as the linear MPC's terminal_weight().
  const HoverStateMatrix& hover_terminal_weight() const { return p_hover_; }
  const Eigen::Matrix3d& input_weight() const { return r_; }             ///< R_u
  const Eigen::Matrix3d& input_rate_weight() const { return r_delta_; }  ///< R_delta
  const Input& input_lower_bound() const { return u_min_; }  ///< (phi, theta, T [m/s^2])
  const Input& input_upper_bound() const { return u_max_; }
  /// Iterate after the last feedback: x_k, k = 0..N (x_0 = the embedded state).
  const StateTrajectory& planned_states() const { return xs_; }
  /// Iterate after the last feedback: u_k, k = 0..N-1 (T mass-normalised).
  const InputTrajectory& planned_inputs() const { return us_; }
  const StateTrajectory& state_reference() const { return x_ref_; }  ///< x_ref,k, k = 0..N
  const InputTrajectory& input_reference() const { return u_ref_; }  ///< u_ref,k, k = 0..N-1
  /// u_-1 of the rate weight in the last feedback.
  const Input& previous_input() const { return u_prev_used_; }
  /// The stage-wise QP of the last SQP iteration (in the step dx, du).
  const StageQp<kNx, kNu>& stage_qp() const { return problem_; }
  /// Condensed Hessian and gradient of the last QP (1/2 dU' H dU + g' dU).
  /// (Empty on the Riccati path, which never condenses.)
  const Eigen::MatrixXd& condensed_hessian() const { return qp_.condensed_hessian(); }
  const Eigen::VectorXd& condensed_gradient() const { return qp_.condensed_gradient(); }
  /// The QP solver (either back-end).
  const Qp& qp() const { return qp_; }
  /// The QP path in use (kAuto resolved).
  QpMethod qp_method() const { return qp_.method(); }
  /// Statistics of the last QP solve, whichever path solved it.
  const BoxQpInfo& qp_info() const { return qp_.info(); }
  /// Riccati solver of the Riccati path (nullptr on the condensed path).
  const RiccatiBoxQp<kNx, kNu, kNr>* riccati_qp() const { return qp_.riccati(); }
  /// State Hessian block of stage k = 1..N in the QP (both paths): Q_k plus the tilt curvature
  /// on (phi, theta) (k = N: P).
  const StateMatrix& riccati_state_hessian(int k) const {
    return problem_.q[static_cast<std::size_t>(k)];
  }
  QpStatus last_qp_status() const { return last_qp_status_; }
  /// Max-norm of the last full SQP step (x and u, before any line-search shortening).
  double last_step_norm() const { return last_step_norm_; }
  /// SQP iterations of the last feedback.
  int last_sqp_iterations() const { return last_sqp_iterations_; }
  /// Wall time of the last prepare() [us].
  double last_preparation_time_us() const { return last_prepare_us_; }

 private:
  // Test-only injection of a QP failure (tests/support/qp_failure_injection.hpp).
  friend struct QpFailureInjection;

  void fill_references(const ReferenceHorizon& ref, const Vec3& external_acceleration, double yaw0,
                       double yaw_rate) noexcept;
  void initialise_iterate(const State& x0) noexcept;
  void shift_iterate(double steps) noexcept;
  bool linearise() noexcept;
  bool fill_stage_matrices() noexcept;
  bool prepare_now() noexcept;
  bool solve_qp(const State& x0, bool warm, ControllerOutput* out) noexcept;
  double merit(const StateTrajectory& xs, const InputTrajectory& us, const State& x0,
               double mu) noexcept;
  double line_search(const State& x0) noexcept;
  bool iterate_valid() const noexcept;
  void reset_qp_warm_start() noexcept;
  const Eigen::VectorXd& qp_solution() const noexcept { return active_qp().solution(); }
  // The active-set core: warm start, shift, deadline, statistics, solution.
  BoxActiveSet& active_qp() noexcept { return qp_.active_set(); }
  const BoxActiveSet& active_qp() const noexcept { return qp_.active_set(); }
  void fallback(ControllerStatus status, double yaw_rate, ControllerOutput* out) noexcept;
  void compose_command(const Input& u, double yaw_rate, ControllerOutput* out) const noexcept;

  // Problem (immutable after construction).
  VehicleParams vehicle_;
  NonlinearMpcSettings settings_;
  int n_;
  ShootingIntegrator integrator_;
  YawController yaw_;
  HoverStateMatrix q_hover_;
  HoverStateMatrix p_hover_;
  Eigen::Matrix3d r_;
  Eigen::Matrix3d r_delta_;
  Input u_min_;
  Input u_max_;
  Input step_limit_;  ///< per-iteration trust region on (phi, theta, T); T is not limited

  // Workspace (mutable, sized once).
  AttitudeLoopDynamics model_;
  // The QP of the SQP iteration in the step (dx, du): A_k, B_k, the defects c_k =
  // F(x_k, u_k) - x_k+1, Q_k + T_k (tilt curvature), the linear terms and the step's bounds.
  StageQp<kNx, kNu> problem_;
  Qp qp_;
  std::vector<StateMatrix, Eigen::aligned_allocator<StateMatrix>> q_;  // Q_k (k = N: P)
  StateTrajectory xs_;                                                 // iterate x_k
  InputTrajectory us_;                                                 // iterate u_k
  StateTrajectory x_ref_;
  InputTrajectory u_ref_;
  StateTrajectory dx_;        // state step / free response
  StateTrajectory xs_trial_;  // line-search candidates (converged mode)
  StateTrajectory soc_;       // second-order correction of the states (converged mode)
  InputTrajectory us_trial_;
  double merit_penalty_ = 0.0;
  std::vector<Eigen::Matrix2d, Eigen::aligned_allocator<Eigen::Matrix2d>> tilt_;  // T_k (tilt)
  Input u_prev_ = Input::Zero();
  Input u_prev_used_ = Input::Zero();
  bool have_prev_input_ = false;
  bool have_iterate_ = false;  // xs_, us_ hold a plan (from the last feedback, maybe shifted)
  bool prepared_ = false;      // a_, b_, defect_, H belong to the current (shifted) iterate
  bool have_warm_start_ = false;
  double iterate_time_s_ = 0.0;  // time of x_0 of the iterate (after shifting)
  double last_feedback_time_s_ = 0.0;
  double tick_interval_s_ = 0.0;  // last observed interval between feedbacks
  bool have_feedback_time_ = false;
  QpStatus last_qp_status_ = QpStatus::kNumericalFailure;
  double last_step_norm_ = 0.0;
  int last_sqp_iterations_ = 0;
  double last_prepare_us_ = 0.0;
  double preparation_reserve_us_ = 0.0;  // update(): budget kept for the preparation
  bool force_qp_failure_ = false;
};

}  // namespace mavmpc
