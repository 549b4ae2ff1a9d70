#pragma once
/// \file The condensed back-end of StageQpSolver: a StageQp condensed onto the inputs,
///
///   minimise 1/2 U' H U + g' U   subject to   lb <= U <= ub,
///
/// with H = Gamma' Qbar Gamma + Rbar (+ the Rd terms) and g = Gamma' (Qbar f + qbar) + rbar, f the
/// free response (U = 0) of x_0 and the c_k, solved by BoxQpSolver (the dense active set). H comes
/// from a backward cost-to-go recursion W_N = Q_N, W_m = Q_m + A_m' W_m+1 A_m with
/// S_m = B_m' W_m+1: every block H_m,j = S_m A_m-1 ... A_j+1 B_j (m >= j), O(N^2 nx^2 nu), with
/// no N nx x N nu sensitivity matrix stored; g from a forward pass and an adjoint pass, O(N nx^2).
///
/// The products with A_k are Transition's (DenseTransitionProducts unless the MPC knows zeros
/// of its A_k); the definitions are in src/qp/condensed_stage_qp_impl.hpp, instantiated in
/// src/qp for the dense products and by the MPC that brings its own.
///
/// Unreachable trailing states (NR < NX, the NMPC's yaw): as in RiccatiBoxQp, the last NX - NR
/// states must be neither reached by the inputs nor weighted; they enter the reachable ones only
/// through the known term A_ry y_k, and H and g are built on the NR reachable states. A violated
/// structure is a numerical failure. All memory is allocated in the constructor; condense() and
/// solve() never allocate and never throw.

#include <Eigen/Core>
#include <Eigen/StdVector>
#include <vector>

#include "mavmpc/qp/box_qp.hpp"
#include "mavmpc/qp/stage_qp.hpp"

namespace mavmpc {

/// How CondensedStageQp multiplies by the reachable block A_k of a stage's A: out = A g and
/// out = A' v for NR x C blocks. Dense by default; an MPC whose A_k has known zeros (the NMPC's
/// kinematic rows) passes its own, O(N^2) of the condensing's work being these products. `a` is
/// the stage's whole A (NX x NX, in place), of which the products use the leading NR x NR block
/// (a matrix, not a block expression: these calls are the condensing's inner loop).
template <int NR>
struct DenseTransitionProducts {
  template <class M, int C>
  static void times(const M& a, const Eigen::Matrix<double, NR, C>& g,
                    Eigen::Matrix<double, NR, C>* out) {
    out->noalias() = a.template topLeftCorner<NR, NR>().lazyProduct(g);
  }
  template <class M, int C>
  static void transpose_times(const M& a, const Eigen::Matrix<double, NR, C>& v,
                              Eigen::Matrix<double, NR, C>* out) {
    out->noalias() = a.template topLeftCorner<NR, NR>().transpose().lazyProduct(v);
  }
};

template <int NX, int NU, int NR = NX, class Transition = DenseTransitionProducts<NR>>
class CondensedStageQp {
  static_assert(NR >= 1 && NR <= NX, "NR: the leading reachable states, 1..NX");

 public:
  using Problem = StageQp<NX, NU>;
  using StateTrajectory = typename Problem::StateTrajectory;

  /// Allocates everything for horizon N. `use`: kConstant when the matrices are set once (the
  /// LMPC: the whole H^-1 is kept), kChangesOften when they change every tick (the NMPC).
  CondensedStageQp(int horizon, const BoxQpSettings& settings, BoxQpSolver::HessianUse use);

  /// Condenses the matrices of p into H and factorises it. False if the data are not finite, the
  /// unreachable structure does not hold or H is not positive definite. Keeps the warm start.
  bool condense(const Problem& p) noexcept;
  /// The condensed gradient g for the vectors of p, then the box QP (warm start as BoxQpSolver).
  /// The matrices must be those of the last condense().
  QpStatus solve(const Problem& p, bool warm_start) noexcept;
  /// States x_0..x_N of the last solution (simulated from p on each call).
  const StateTrajectory& states(const Problem& p) noexcept;

  const Eigen::MatrixXd& hessian() const { return h_; }   ///< H of the last condense()
  const Eigen::VectorXd& gradient() const { return g_; }  ///< g of the last solve()
  BoxQpSolver& qp() { return qp_; }
  const BoxQpSolver& qp() const { return qp_; }

 private:
  static constexpr int kNy = NX - NR;
  // Stage k's A (the products take its reachable block) and the reachable blocks of its B and
  // Q, in place in p.
  const typename Problem::StateMatrix& a_of(const Problem& p, int k) const {
    return p.a[static_cast<std::size_t>(a_stage_[static_cast<std::size_t>(k)])];
  }
  auto b_r(const Problem& p, int k) const {
    return p.b[static_cast<std::size_t>(b_stage_[static_cast<std::size_t>(k)])]
        .template topRows<NR>();
  }
  auto q_rr(const Problem& p, int k) const {
    return p.q[static_cast<std::size_t>(q_stage_[static_cast<std::size_t>(k)])]
        .template topLeftCorner<NR, NR>();
  }
  using RMatrix = Eigen::Matrix<double, NR, NR>;
  using RInputMatrix = Eigen::Matrix<double, NR, NU>;
  using RVector = Eigen::Matrix<double, NR, 1>;

  int n_;
  BoxQpSolver::HessianUse use_;
  BoxQpSolver qp_;
  // The stage whose A, B, Q each stage reads (itself, or an equal earlier one: see condense()).
  std::vector<int> a_stage_;                     // k < N
  std::vector<int> b_stage_;                     // k < N
  std::vector<int> q_stage_;                     // k = 1..N (entry 0 unused)
  Eigen::Matrix<double, NU, Eigen::Dynamic> s_;  // S_m = B_m' W_m+1 (NU x NR N)
  Eigen::MatrixXd h_;
  Eigen::VectorXd g_;
  Eigen::Matrix<double, NR, Eigen::Dynamic> f_;  // free response of the reachable states
  StateTrajectory xs_;                           // states of the solution
  bool condensed_ = false;
};

extern template class CondensedStageQp<8, 3>;
extern template class CondensedStageQp<9, 3>;
extern template class CondensedStageQp<9, 3, 8>;

}  // namespace mavmpc
