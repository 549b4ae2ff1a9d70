#pragma once
/// \file One QP interface over both back-ends for a StageQp: the condensed dense active set
/// (CondensedStageQp: condensing, then BoxQpSolver) or the stage-wise Riccati active set
/// (RiccatiBoxQp), chosen by qp_method at construction. Both run the same active-set method
/// (BoxActiveSet), so an MPC has one QP code path: fill the StageQp, prepare() when its matrices
/// change, solve() every tick, and the warm start, shift, deadline, statistics and solution
/// through active_set(). Neither prepare() nor solve() allocates or throws.

#include <optional>

#include "mavmpc/qp/condensed_stage_qp.hpp"
#include "mavmpc/qp/qp_method.hpp"
#include "mavmpc/qp/riccati_box_qp.hpp"
#include "mavmpc/qp/stage_qp.hpp"

namespace mavmpc {

/// Transition: the condensed back-end's products with A_k (see CondensedStageQp).
template <int NX, int NU, int NR = NX, class Transition = DenseTransitionProducts<NR>>
class StageQpSolver {
 public:
  using Problem = StageQp<NX, NU>;
  using Riccati = RiccatiBoxQp<NX, NU, NR>;
  using Condensed = CondensedStageQp<NX, NU, NR, Transition>;
  using StateTrajectory = typename Problem::StateTrajectory;

  /// The back-end of `method` (kAuto must be resolved first: kAuto is taken as kCondensed) for
  /// p's horizon and input weights. `constant_matrices`: the matrices are prepared once (the
  /// condensed back-end then keeps the whole H^-1). Throws ConfigError on bad sizes or settings.
  StageQpSolver(QpMethod method, const Problem& p, const BoxQpSettings& settings,
                bool constant_matrices)
      : method_(method == QpMethod::kRiccati ? QpMethod::kRiccati : QpMethod::kCondensed) {
    if (method_ == QpMethod::kRiccati) {
      riccati_.emplace(p.horizon(), settings, p.r, p.r_delta);
    } else {
      condensed_.emplace(p.horizon(), settings,
                         constant_matrices ? BoxQpSolver::HessianUse::kConstant
                                           : BoxQpSolver::HessianUse::kChangesOften);
    }
  }

  QpMethod method() const { return method_; }

  /// The matrices of p changed: condense and factorise H, or run the Riccati matrix recursion
  /// for the warm start's working set. False if that fails (solve() then reports it too).
  bool prepare(const Problem& p) noexcept {
    if (condensed_) return condensed_->condense(p);
    bind(p);
    riccati_->invalidate_factorization();
    return riccati_->factorize();
  }
  /// Solves the QP for the vectors of p (its matrices as last prepared).
  QpStatus solve(const Problem& p, bool warm_start) noexcept {
    if (condensed_) return condensed_->solve(p, warm_start);
    bind(p);
    return riccati_->solve(p.x0, p.c, p.ql, p.rl, p.lb, p.ub, warm_start);
  }
  /// States x_0..x_N of the last solution (kOptimal, kIterationLimit).
  const StateTrajectory& states(const Problem& p) noexcept {
    return condensed_ ? condensed_->states(p) : riccati_->states();
  }

  /// The active-set core: working set, warm start, shift, deadline, statistics and solution.
  BoxActiveSet& active_set() noexcept {
    return condensed_ ? condensed_->qp().active_set() : riccati_->active_set();
  }
  const BoxActiveSet& active_set() const noexcept {
    return condensed_ ? condensed_->qp().active_set() : riccati_->active_set();
  }
  const Eigen::VectorXd& solution() const { return active_set().solution(); }
  const Eigen::VectorXd& multipliers() const { return active_set().multipliers(); }
  const BoxQpInfo& info() const { return active_set().info(); }
  const std::vector<BoundState>& working_set() const { return active_set().working_set(); }

  /// The back-ends, for inspection (nullptr when not in use).
  const Condensed* condensed() const { return condensed_ ? &*condensed_ : nullptr; }
  const Riccati* riccati() const { return riccati_ ? &*riccati_ : nullptr; }
  /// H and g of the condensed back-end (empty on the Riccati path, which never forms them).
  const Eigen::MatrixXd& condensed_hessian() const {
    return condensed_ ? condensed_->hessian() : empty_h_;
  }
  const Eigen::VectorXd& condensed_gradient() const {
    return condensed_ ? condensed_->gradient() : empty_g_;
  }

 private:
  // RiccatiBoxQp reads the stage matrices in place: point it at p's (again if p moved).
  void bind(const Problem& p) noexcept {
    if (bound_ == &p.a) return;
    riccati_->set_stage_matrices(p.a.data(), p.b.data(), p.q.data());
    bound_ = &p.a;
  }

  QpMethod method_;
  std::optional<Condensed> condensed_;
  std::optional<Riccati> riccati_;
  const void* bound_ = nullptr;
  Eigen::MatrixXd empty_h_;
  Eigen::VectorXd empty_g_;
};

}  // namespace mavmpc
