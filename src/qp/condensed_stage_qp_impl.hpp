#pragma once
/// \file The definitions of CondensedStageQp (include/mavmpc/qp/condensed_stage_qp.hpp), for
/// the explicit instantiations: src/qp/condensed_stage_qp.cpp (the dense products) and an MPC
/// that brings its own products with A_k (src/control/nmpc.cpp).

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/qp/condensed_stage_qp.hpp"

namespace mavmpc {

template <int NX, int NU, int NR, class Transition>
CondensedStageQp<NX, NU, NR, Transition>::CondensedStageQp(int horizon,
                                                           const BoxQpSettings& settings,
                                                           BoxQpSolver::HessianUse use)
    : n_((require_in_range("condensed_qp", "horizon", horizon, Range::closed(1, 1e5)), horizon)),
      use_(use),
      qp_(NU * horizon, settings) {
  const auto sz = static_cast<std::size_t>(n_);
  a_stage_.assign(sz, 0);
  b_stage_.assign(sz, 0);
  q_stage_.assign(sz + 1, 0);
  s_ = Eigen::Matrix<double, NU, Eigen::Dynamic>::Zero(NU, NR * n_);
  h_ = Eigen::MatrixXd::Zero(NU * n_, NU * n_);
  g_ = Eigen::VectorXd::Zero(NU * n_);
  f_ = Eigen::Matrix<double, NR, Eigen::Dynamic>::Zero(NR, n_ + 1);
  xs_ = StateTrajectory::Zero(NX, n_ + 1);
}

template <int NX, int NU, int NR, class Transition>
bool CondensedStageQp<NX, NU, NR, Transition>::condense(const Problem& p) noexcept {
  condensed_ = false;
  if (p.horizon() != n_) return false;
  // The unreachable structure is checked exactly (isZero(0.0) is false for NaN). Finiteness is
  // not checked here: a NaN or an infinity in R, Rd, B_k, Q_k or A_k (k >= 1) reaches H
  // (0 * NaN is NaN), whose factorisation then fails; one in A_0 reaches g only, which
  // BoxQpSolver::solve rejects.
  // With kConstant (the matrices set once) a stage equal to the previous one reads the previous
  // one's matrix, so a time-invariant QP (the LMPC) reads one A, B and Q per tick; otherwise the
  // comparisons would cost every tick for nothing.
  const bool share = use_ == BoxQpSolver::HessianUse::kConstant;
  auto same = [](const auto& x, const auto& y) { return (x.array() == y.array()).all(); };
  bool ok = true;
  for (int k = 0; k < n_; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    if constexpr (kNy > 0) {
      ok = ok && p.a[ku].template bottomLeftCorner<kNy, NR>().isZero(0.0) &&
           p.b[ku].template bottomRows<kNy>().isZero(0.0);
    }
    a_stage_[ku] = k;
    b_stage_[ku] = k;
    if (share && k > 0 &&
        same(a_of(p, k).template topLeftCorner<NR, NR>(),
             a_of(p, k - 1).template topLeftCorner<NR, NR>()))
      a_stage_[ku] = a_stage_[ku - 1];
    if (share && k > 0 && same(b_r(p, k), b_r(p, k - 1))) b_stage_[ku] = b_stage_[ku - 1];
  }
  for (int k = 1; k <= n_; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    if constexpr (kNy > 0) {
      ok = ok && p.q[ku].template bottomRows<kNy>().isZero(0.0) &&
           p.q[ku].template rightCols<kNy>().isZero(0.0);
    }
    q_stage_[ku] = k;
    if (share && k > 1 && same(q_rr(p, k), q_rr(p, k - 1))) q_stage_[ku] = q_stage_[ku - 1];
  }
  if (!ok) return false;
  // Cost-to-go W_m and S_m = B_m' W_m+1, backwards. Fixed-size products as lazy
  // (coefficient-based) ones: Eigen's blocked GEMM is several times slower at these sizes.
  RMatrix w = q_rr(p, n_);
  RMatrix wa, awa;
  for (int m = n_ - 1; m >= 0; --m) {
    s_.template block<NU, NR>(0, NR * m).noalias() = b_r(p, m).transpose().lazyProduct(w);
    if (m == 0) break;
    Transition::transpose_times(a_of(p, m), w, &wa);                         // A' W
    Transition::transpose_times(a_of(p, m), RMatrix(wa.transpose()), &awa);  // A' W A (W = W')
    w = q_rr(p, m) + 0.5 * (awa + awa.transpose());
  }
  // H_m,j = S_m Gamma_m+1,j with Gamma_m+1,j = A_m Gamma_m,j carried forward from B_j.
  RInputMatrix gk, gn;
  Eigen::Matrix<double, NU, NU> blk;
  for (int j = 0; j < n_; ++j) {
    gk = b_r(p, j);
    blk.noalias() = s_.template block<NU, NR>(0, NR * j).lazyProduct(gk);
    h_.template block<NU, NU>(NU * j, NU * j) = 0.5 * (blk + blk.transpose()) + p.r;
    for (int m = j + 1; m < n_; ++m) {
      Transition::times(a_of(p, m), gk, &gn);
      gk = gn;
      blk.noalias() = s_.template block<NU, NR>(0, NR * m).lazyProduct(gk);
      h_.template block<NU, NU>(NU * m, NU * j) = blk;
      h_.template block<NU, NU>(NU * j, NU * m) = blk.transpose();
    }
  }
  // The rate weight sum_k |u_k - u_k-1|^2_Rd, u_-1 fixed (its term is in r_0).
  for (int k = 0; k < n_; ++k) {
    h_.template block<NU, NU>(NU * k, NU * k) += p.r_delta;
    if (k + 1 < n_) {
      h_.template block<NU, NU>(NU * k, NU * k) += p.r_delta;
      h_.template block<NU, NU>(NU * k, NU * (k + 1)) -= p.r_delta;
      h_.template block<NU, NU>(NU * (k + 1), NU * k) -= p.r_delta;
    }
  }
  condensed_ = qp_.set_hessian(h_, use_);
  return condensed_;
}

template <int NX, int NU, int NR, class Transition>
QpStatus CondensedStageQp<NX, NU, NR, Transition>::solve(const Problem& p,
                                                         bool warm_start) noexcept {
  BoxActiveSet& core = qp_.active_set();
  if (!condensed_ || p.horizon() != n_ || p.lb.size() != NU * n_ || p.ub.size() != NU * n_) {
    return core.reject(QpStatus::kNumericalFailure);
  }
  // x_0, c, q and r are not checked here: each reaches an entry of g through the products
  // below (0 * NaN and 0 * inf are NaN), and BoxQpSolver rejects a non-finite g.
  // Free response f of the reachable states (U = 0); the unreachable ones y follow their own
  // dynamics and enter through A_ry y_k (they carry no cost).
  f_.col(0) = p.x0.template head<NR>();
  RVector t, fk;
  if constexpr (kNy > 0) {
    if (!p.ql.template bottomRows<kNy>().rightCols(n_).isZero(0.0)) {
      return core.reject(QpStatus::kNumericalFailure);
    }
    Eigen::Matrix<double, kNy, 1> y = p.x0.template tail<kNy>(), yn;
    for (int k = 0; k < n_; ++k) {
      const auto& a = p.a[static_cast<std::size_t>(k)];
      fk = f_.col(k);
      Transition::times(a_of(p, k), fk, &t);
      t.noalias() += a.template topRightCorner<NR, kNy>().lazyProduct(y);
      yn.noalias() = a.template bottomRightCorner<kNy, kNy>().lazyProduct(y);
      y = yn + p.c.col(k).template tail<kNy>();
      f_.col(k + 1) = t + p.c.col(k).template head<NR>();
    }
  } else {
    for (int k = 0; k < n_; ++k) {
      fk = f_.col(k);
      Transition::times(a_of(p, k), fk, &t);
      f_.col(k + 1) = t + p.c.col(k);
    }
  }
  // Adjoint: lambda_N = Q_N f_N + q_N, g_k = r_k + B_k' lambda_k+1,
  // lambda_k = Q_k f_k + q_k + A_k' lambda_k+1.
  RVector lam = p.ql.col(n_).template head<NR>();
  lam.noalias() += q_rr(p, n_).lazyProduct(f_.col(n_));
  RVector next, at_lam;
  Eigen::Matrix<double, NU, 1> gk;
  for (int k = n_ - 1; k >= 0; --k) {
    gk = p.rl.col(k);
    gk.noalias() += b_r(p, k).transpose().lazyProduct(lam);
    g_.template segment<NU>(NU * k) = gk;
    if (k == 0) break;
    next = p.ql.col(k).template head<NR>();
    next.noalias() += q_rr(p, k).lazyProduct(f_.col(k));
    Transition::transpose_times(a_of(p, k), lam, &at_lam);
    lam = next + at_lam;
  }
  return qp_.solve(g_, p.lb, p.ub, warm_start);
}

template <int NX, int NU, int NR, class Transition>
const typename CondensedStageQp<NX, NU, NR, Transition>::StateTrajectory&
CondensedStageQp<NX, NU, NR, Transition>::states(const Problem& p) noexcept {
  const Eigen::VectorXd& u = qp_.solution();
  xs_.col(0) = p.x0;
  // Lazy products into fixed-size vectors: a 9-state product would otherwise go to Eigen's
  // general matrix-vector kernel, whose call costs more than the product.
  typename Problem::StateVector t, xk;
  Eigen::Matrix<double, NU, 1> uk;
  for (int k = 0; k < n_; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    xk = xs_.col(k);
    uk = u.template segment<NU>(NU * k);
    t.noalias() = p.a[ku].lazyProduct(xk);
    t.noalias() += p.b[ku].lazyProduct(uk);
    xs_.col(k + 1) = t + p.c.col(k);
  }
  return xs_;
}

}  // namespace mavmpc
