#pragma once
/// \file Box-constrained dense QP solver for condensed MPC problems.
///
///   minimise 1/2 U' H U + g' U   subject to   lb <= U <= ub,   H symmetric positive definite.
///
/// Active-set method on the bounds: a few primal-dual active-set passes (add every violated
/// bound, drop every wrong-signed multiplier at once), then a primal active-set loop (one bound
/// per iteration, monotone, finite) if those have not converged. The Hessian is factorised once
/// (set_hessian: a Cholesky factor; the columns of H^-1 that the working set needs are computed
/// from it on first use and cached); every equality-constrained subproblem with working set W
/// is then solved through the Schur complement S = (H^-1)_WW, whose Cholesky factor is updated by
/// one row/column append (bound added) or a row/column deletion plus a rank-one update (bound
/// dropped) per active-set change, O(|W|^2) each. Warm starts reuse the previous working set
/// (optionally shifted by whole stages for receding-horizon use). All memory is allocated in the
/// constructor; set_hessian() and solve() never allocate and never throw.

#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace mavmpc {

/// Outcome of a QP solve.
enum class QpStatus {
  kOptimal,           ///< KKT conditions hold to the tolerance
  kIterationLimit,    ///< iteration cap reached; solution() is feasible but maybe not optimal
  kInfeasible,        ///< some lb_i > ub_i; solution() is meaningless
  kNumericalFailure,  ///< H not positive definite, NaN/inf data, or a breakdown in the factor
};
const char* to_string(QpStatus s);

/// Solver options. Validated by validate(), which throws ConfigError.
struct BoxQpSettings {
  /// Cap on subproblem solves (each adds or drops at most one bound) [-], >= 0. With 0 the solver
  /// returns the projection of the first subproblem's solution onto the box (kIterationLimit).
  int max_iterations = 100;
  /// Optimality tolerance on the multiplier signs, relative to 1 + |g|_inf [-], > 0.
  double tolerance = 1e-10;

  void validate(const std::string& where = "box_qp") const;
};

/// Statistics of the last solve.
struct BoxQpInfo {
  QpStatus status = QpStatus::kNumericalFailure;
  /// Subproblem solves after the first one (0: the warm or cold guess was already optimal).
  int iterations = 0;
  int working_set_changes = 0;  ///< bounds added plus bounds dropped
  int active_bounds = 0;        ///< size of the final working set
  double kkt_residual = 0.0;    ///< max violation of stationarity/feasibility/sign/complementarity
  /// The solve stopped early because the deadline of set_deadline() had passed (the status is
  /// then kIterationLimit, with the same guarantee: a feasible, maybe suboptimal point).
  bool deadline_reached = false;
};

/// Where a variable sits in the working set.
enum class BoundState : std::int8_t { kFree = 0, kLower = 1, kUpper = 2 };

/// Dense box-QP solver of fixed size n (set at construction).
class BoxQpSolver {
 public:
  /// Allocates everything for n variables. Throws ConfigError if n < 1 or settings are invalid.
  explicit BoxQpSolver(int n, const BoxQpSettings& settings = {});

  int size() const { return n_; }
  const BoxQpSettings& settings() const { return settings_; }

  /// Stores and factorises H (n x n, symmetric positive definite; only the lower triangle is
  /// read). Returns false if H is not numerically positive definite or not finite; solve() then
  /// reports kNumericalFailure until a good H is set. Never allocates. Keeps the warm start.
  bool set_hessian(const Eigen::Ref<const Eigen::MatrixXd>& h) noexcept {
    return set_hessian(h, HessianUse::kChangesOften);
  }
  /// How H will be used: kChangesOften (NMPC: re-set every tick) computes only the Cholesky
  /// factor and the working set's columns of H^-1; kConstant (LMPC: set once) computes the whole
  /// H^-1, which makes every later solve cheaper (one matrix-vector product for -H^-1 g).
  enum class HessianUse { kChangesOften, kConstant };
  bool set_hessian(const Eigen::Ref<const Eigen::MatrixXd>& h, HessianUse use) noexcept;
  bool has_hessian() const { return hessian_ok_; }

  /// Solves the QP for the stored H. With warm_start the previous working set (see
  /// shift_warm_start) seeds the active set; otherwise it starts from the projection of the
  /// unconstrained minimiser. Infinite bounds are allowed. Never allocates.
  QpStatus solve(const Eigen::Ref<const Eigen::VectorXd>& g,
                 const Eigen::Ref<const Eigen::VectorXd>& lb,
                 const Eigen::Ref<const Eigen::VectorXd>& ub, bool warm_start) noexcept;

  /// Primal solution U of the last solve.
  const Eigen::VectorXd& solution() const { return x_; }
  /// Bound multipliers y of the last solve, with H U + g + y = 0: y_i <= 0 at a lower bound,
  /// y_i >= 0 at an upper bound, 0 for free variables.
  const Eigen::VectorXd& multipliers() const { return y_; }
  const BoxQpInfo& info() const { return info_; }
  /// Working-set state of each variable after the last solve (the next warm start).
  const std::vector<BoundState>& working_set() const { return state_; }

  /// Receding-horizon shift of the warm start: variable i takes the state of i + block * steps;
  /// the last `steps` blocks repeat the last block. block must divide n.
  void shift_warm_start(int block, int steps) noexcept;
  /// Forgets the warm start (the next warm solve starts cold).
  void reset_warm_start() noexcept;

  /// Wall-clock deadline for the following solves: once it has passed, solve() stops at the
  /// next iteration boundary as at the iteration cap (the first subproblem solve always runs).
  void set_deadline(std::chrono::steady_clock::time_point deadline) noexcept {
    deadline_ = deadline;
    has_deadline_ = true;
  }
  void clear_deadline() noexcept { has_deadline_ = false; }

  /// KKT residual of (x, y) for the stored H: max of |H x + g + y|_inf, bound violation, wrong
  /// multiplier signs and complementarity |y_i| * distance to the bound. Never allocates.
  double kkt_residual(const Eigen::Ref<const Eigen::VectorXd>& g,
                      const Eigen::Ref<const Eigen::VectorXd>& lb,
                      const Eigen::Ref<const Eigen::VectorXd>& ub) const noexcept;

 private:
  // Working-set Schur factor operations (L L' = (H^-1)_WW, W in order of wlist_).
  bool append_to_working_set(int var, BoundState side) noexcept;
  void remove_from_working_set(int position) noexcept;
  // Solves the subproblem with U_W at its bounds: xs_ and lam_ (multipliers in wlist_ order).
  void solve_subproblem(const Eigen::Ref<const Eigen::VectorXd>& lb,
                        const Eigen::Ref<const Eigen::VectorXd>& ub) noexcept;
  double bound_value(int var, const Eigen::Ref<const Eigen::VectorXd>& lb,
                     const Eigen::Ref<const Eigen::VectorXd>& ub) const noexcept;
  QpStatus finish(QpStatus status, const Eigen::Ref<const Eigen::VectorXd>& g,
                  const Eigen::Ref<const Eigen::VectorXd>& lb,
                  const Eigen::Ref<const Eigen::VectorXd>& ub) noexcept;

  // Problem (changes only in set_hessian).
  int n_;
  BoxQpSettings settings_;
  Eigen::MatrixXd h_;     // H (lower and upper filled)
  Eigen::MatrixXd chol_;  // Cholesky factor L of H = L L' (lower triangle)
  // Columns of H^-1, computed from chol_ only when a variable enters the working set (two
  // triangular solves each) and cached until the next set_hessian: a re-factorisation then
  // costs one Cholesky (n^3/3) instead of a full inverse (about 4 n^3/3).
  mutable Eigen::MatrixXd hinv_;
  mutable std::vector<char> hinv_ready_;
  Eigen::MatrixXd rhs_;         // scratch: unit right-hand sides of the warm-start columns
  std::vector<int> rhs_index_;  // scratch: their variables
  bool full_inverse_ = false;   // every column of hinv_ is ready
  const double* hinv_column(int j) const noexcept;
  bool hessian_ok_ = false;
  bool out_of_time() noexcept;  // deadline set and passed (records it in info_)
  std::chrono::steady_clock::time_point deadline_{};
  bool has_deadline_ = false;

  // Workspace (mutable, reused every solve).
  Eigen::VectorXd x_;              // current iterate / solution
  Eigen::VectorXd y_;              // multipliers
  Eigen::VectorXd ug_;             // unconstrained minimiser -H^-1 g
  Eigen::VectorXd xs_;             // subproblem solution
  Eigen::VectorXd lam_;            // subproblem multipliers, wlist_ order
  Eigen::VectorXd tmp_;            // scratch of length n
  Eigen::MatrixXd l_;              // Cholesky factor of the Schur complement (top-left m x m)
  std::vector<int> wlist_;         // working set, in factor order (capacity n)
  std::vector<int> drop_;          // scratch: positions to drop in a primal-dual pass
  std::vector<BoundState> state_;  // per-variable working-set state
  bool factor_valid_ = false;      // l_ factors (H^-1)_WW for the current wlist_
  BoxQpInfo info_;
};

}  // namespace mavmpc
