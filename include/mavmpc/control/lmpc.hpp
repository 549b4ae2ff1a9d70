#pragma once
/// \file Linear model predictive controller of paper §4 on the project's own box-QP solver.
///
/// Each update solves eq. (7) for the hover model (eq. 8, see model/linear_model.hpp) with the
/// disturbance held constant over the horizon, in condensed form: the inputs U = (u_0..u_N-1)
/// are the only variables and the input boxes U of eq. (7) the only constraints, so the Hessian
/// is constant and factorised once at construction; each tick builds the gradient by a backward
/// recursion and warm-starts the active-set solver from the previous tick's working set.
/// The MPC fills one stage-wise StageQp (the stage matrices once, the vectors every tick) and
/// StageQpSolver solves it: condensed (the above), or for long horizons (qp_method, see
/// kLmpcRiccatiFrom) stage-wise by RiccatiBoxQp, whose work per tick grows linearly with N.

#include <Eigen/Core>
#include <Eigen/StdVector>
#include <optional>
#include <string>
#include <vector>

#include "mavmpc/control/controller.hpp"
#include "mavmpc/control/mpc_cost.hpp"
#include "mavmpc/control/yaw_controller.hpp"
#include "mavmpc/core/enum_names.hpp"
#include "mavmpc/model/linear_model.hpp"
#include "mavmpc/model/vehicle_params.hpp"
#include "mavmpc/qp/qp_method.hpp"
#include "mavmpc/qp/stage_qp.hpp"
#include "mavmpc/qp/stage_qp_solver.hpp"

namespace mavmpc {

/// Settings of the linear MPC: the cost (MpcCostSettings, shared with the NMPC) and the QP
/// options. Flat, with units; validate() names the offending field.
///
/// Default weights follow the open-source release of the paper's controller (mav_control_rw
/// linear MPC: positions 40/40/60, velocities 20/20/25, attitude 20/20, commands 35/35/2) with the
/// command weights lowered to 25/25/1 for a quicker response. On the hover model a 10 m step in x
/// (NEO, N = 20, dt = 0.1 s) then rises to 90 % in 2.5 s and settles to 2 % in 3.6 s without
/// overshoot, with pitch and thrust on their limits for the first second: the position weight
/// is large enough that the limits, not the weights, shape large manoeuvres, while velocity and
/// attitude weights keep the response damped (tests/control/test_lmpc.cpp checks < 5 % overshoot).
/// What the linear MPC's attitude states and commands stand for (YAML `lmpc: tilt_model`).
enum class TiltModel {
  /// The paper's §4: the angles themselves, the model's acceleration g theta (small angles).
  kSmallAngle,
  /// The tilt coordinates of control/tilt_coordinates.hpp (tan theta, tan phi / cos theta): the
  /// model's acceleration is the one eq. (9)'s thrust delivers, g tan theta, at any tilt.
  kTangent,
};

const char* to_string(TiltModel m);

/// The words of `tilt_model:` in the files.
inline constexpr EnumName<TiltModel> kTiltModelNames[] = {{TiltModel::kSmallAngle, "small_angle"},
                                                          {TiltModel::kTangent, "tangent"}};

struct LinearMpcSettings : MpcCostSettings {
  int qp_max_iterations = 100;
  double qp_tolerance = 1e-10;
  /// auto is condensed for N below kLmpcRiccatiFrom and Riccati from there (the measured
  /// crossover, docs/lmpc.md).
  QpMethod qp_method = QpMethod::kAuto;
  /// Once the budget has passed the QP stops at its next iteration boundary and the best
  /// feasible input so far is used, with status kDeadline. The first subproblem solve always
  /// runs, so 0 means "one step".
  std::optional<double> deadline_us;
  TiltModel tilt_model = TiltModel::kSmallAngle;  ///< the paper's by default (docs/lmpc.md)

  /// The cost's fields and the QP options, declared once (mavmpc/core/setting_fields.hpp).
  static auto fields();

  /// Throws ConfigError "<where>: '<field>' = <value>: must be <range>".
  void validate(const std::string& where = "lmpc") const;
};

inline auto LinearMpcSettings::fields() {
  using S = LinearMpcSettings;
  return std::tuple_cat(
      MpcCostSettings::fields(),
      std::make_tuple(
          setting("qp_max_iterations", &S::qp_max_iterations, "-", Range::closed(0, 10000),
                  "cap on active-set iterations per update"),
          setting("qp_tolerance", &S::qp_tolerance, "-", Range::open_closed(0.0, 1e-3),
                  "relative multiplier-sign tolerance of the QP"),
          choice_setting("qp_method", &S::qp_method, kQpMethodNames,
                         "the QP path: auto (condensed for N < 30, Riccati from N = 30, "
                         "kLmpcRiccatiFrom), condensed or riccati"),
          setting("deadline_us", &S::deadline_us, "us", Range::closed(0, 1e6),
                  "optional per-tick time budget (`controller: deadline_us`, both MPCs)")
              .with(kSettingControllerKey),
          choice_setting("tilt_model", &S::tilt_model, kTiltModelNames,
                         "what the attitude rows stand for: small_angle (the paper's angles, "
                         "acceleration g theta) or tangent (tilt coordinates, eq. 9's g tan "
                         "theta)")));
}

struct QpFailureInjection;  // defined by the tests only

/// Horizon from which qp_method = kAuto picks the Riccati path for the linear MPC.
inline constexpr int kLmpcRiccatiFrom = 30;

/// Linear MPC for trajectory tracking (paper §4).
class LinearMpc final : public Controller {
 public:
  using InputStageMatrix = Eigen::Matrix<double, kHoverInputSize, kHoverStateSize>;
  using StateTrajectory = Eigen::Matrix<double, kHoverStateSize, Eigen::Dynamic>;
  using InputTrajectory = Eigen::Matrix<double, kHoverInputSize, Eigen::Dynamic>;
  using Qp = StageQpSolver<kHoverStateSize, kHoverInputSize>;

  /// Discretises the model, solves the DARE for P and the LQR gain, condenses and factorises the
  /// Hessian and allocates every buffer. Throws ConfigError on invalid settings or vehicle.
  LinearMpc(const VehicleParams& vehicle, const LinearMpcSettings& settings);

  std::string name() const override { return "lmpc"; }
  int horizon_steps() const override { return n_; }
  double horizon_dt_s() const override { return settings_.dt_s; }
  /// One tick: needs input.reference with at least N + 1 points at dt_s. Never allocates.
  ControllerOutput update(const ControllerInput& input) noexcept override;
  void reset() noexcept override;

  // ---- inspection (tests, logging) ----
  const LinearMpcSettings& settings() const { return settings_; }
  const HoverModel& model() const { return model_; }
  const HoverStateMatrix& state_weight() const { return q_; }  ///< Q_x
  const Eigen::Matrix3d& input_weight() const { return r_; }   ///< R_u
  const Eigen::Matrix3d& input_rate_weight() const { return r_delta_; }
  const HoverStateMatrix& terminal_weight() const { return p_; }  ///< P from the DARE
  const InputStageMatrix& lqr_gain() const { return k_; }         ///< K of the fallback
  /// The QP path in use (kAuto resolved).
  QpMethod qp_method() const { return qp_.method(); }
  /// The stage-wise QP of the last update (heading-free; T_cmd in m/s^2).
  const StageQp<kHoverStateSize, kHoverInputSize>& stage_qp() const { return problem_; }
  /// Condensed Hessian (empty on the Riccati path, which never forms it).
  const Eigen::MatrixXd& condensed_hessian() const { return qp_.condensed_hessian(); }
  /// Gradient of the condensed QP of the last update (1/2 U'HU + g'U; empty on the Riccati path).
  const Eigen::VectorXd& condensed_gradient() const { return qp_.condensed_gradient(); }
  const Eigen::VectorXd& input_lower_bounds() const { return problem_.lb; }  ///< 3N, heading-free
  const Eigen::VectorXd& input_upper_bounds() const { return problem_.ub; }
  /// U of the last successful QP solve: u_k = U.segment<3>(3k), heading-free, T_cmd in m/s^2.
  const Eigen::VectorXd& planned_inputs() const { return qp_.solution(); }
  /// x_ref,k, k = 0..N, of the last update.
  const StateTrajectory& state_reference() const { return x_ref_; }
  /// u_ref,k, k = 0..N-1, of the last update (eq. 10 minus the disturbance).
  const InputTrajectory& input_reference() const { return u_ref_; }
  /// x_0 of the last update (heading-free attitude).
  const HoverStateVector& initial_state() const { return x0_; }
  /// u_-1 used by the input-rate weight in the last update.
  const HoverInputVector& previous_input() const { return u_prev_used_; }
  const HoverInputVector& applied_input() const { return u_applied_; }  ///< heading-free u_0
  /// The QP solver (either back-end).
  const Qp& qp() const { return qp_; }
  /// Statistics of the last QP solve, whichever path solved it.
  const BoxQpInfo& qp_info() const { return qp_.info(); }
  /// Riccati solver of the Riccati path (nullptr on the condensed path).
  const RiccatiBoxQp<kHoverStateSize, kHoverInputSize>* riccati_qp() const { return qp_.riccati(); }
  QpStatus last_qp_status() const { return last_qp_status_; }

 private:
  // The active-set core: warm start, shift, deadline, statistics, solution.
  BoxActiveSet& active_qp() noexcept { return qp_.active_set(); }
  // Test-only injection of a QP failure (tests/support/qp_failure_injection.hpp).
  friend struct QpFailureInjection;

  void fill_references(const ReferenceHorizon& ref, const Vec3& force_n) noexcept;
  void fill_stage_vectors(const Vec3& force_n) noexcept;
  HoverInputVector lqr_input() const noexcept;
  HoverInputVector clamp_input(const HoverInputVector& u, bool* clamped) const noexcept;
  void compose_command(const HoverInputVector& u, double roll, double pitch, double yaw,
                       const ReferencePoint& ref_now, ControllerOutput* out) const noexcept;

  // Problem (immutable after construction).
  VehicleParams vehicle_;
  LinearMpcSettings settings_;
  int n_;
  HoverModel model_;
  HoverStateMatrix q_;
  Eigen::Matrix3d r_;
  Eigen::Matrix3d r_delta_;
  HoverStateMatrix p_;
  InputStageMatrix k_;
  HoverInputVector u_min_;
  HoverInputVector u_max_;
  YawController yaw_;

  // Workspace (mutable, reused every tick): the QP (its matrices set once) and its solver.
  StageQp<kHoverStateSize, kHoverInputSize> problem_;
  Qp qp_;
  StateTrajectory x_ref_;
  InputTrajectory u_ref_;
  HoverStateVector x0_ = HoverStateVector::Zero();
  HoverInputVector u_prev_ = HoverInputVector::Zero();
  HoverInputVector u_prev_used_ = HoverInputVector::Zero();
  HoverInputVector u_applied_ = HoverInputVector::Zero();
  bool have_prev_input_ = false;
  bool have_warm_start_ = false;
  double warm_start_time_s_ = 0.0;
  QpStatus last_qp_status_ = QpStatus::kNumericalFailure;
  bool force_qp_failure_ = false;
};

}  // namespace mavmpc
