#include "mavmpc/qp/condensed_stage_qp.hpp"

#include "mavmpc/core/config_error.hpp"

namespace mavmpc {

template <int NX, int NU, int NR>
CondensedStageQp<NX, NU, NR>::CondensedStageQp(int horizon, const BoxQpSettings& settings,
                                               BoxQpSolver::HessianUse use)
    : n_((require_in_range("condensed_qp", "horizon", horizon, Range::closed(1, 1e5)), horizon)),
      use_(use),
      qp_(NU * horizon, settings) {
  const auto sz = static_cast<std::size_t>(n_);
  ar_.assign(sz, RMatrix::Zero());
  br_.assign(sz, RInputMatrix::Zero());
  qr_.assign(sz + 1, RMatrix::Zero());
  arp_.assign(sz, nullptr);
  brp_.assign(sz, nullptr);
  qrp_.assign(sz + 1, nullptr);
  s_ = Eigen::Matrix<double, NU, Eigen::Dynamic>::Zero(NU, NR * n_);
  h_ = Eigen::MatrixXd::Zero(NU * n_, NU * n_);
  g_ = Eigen::VectorXd::Zero(NU * n_);
  f_ = Eigen::Matrix<double, NR, Eigen::Dynamic>::Zero(NR, n_ + 1);
  xs_ = StateTrajectory::Zero(NX, n_ + 1);
}

namespace {

// Exact equality with an early exit (the stages of a time-varying QP differ in a leading entry).
template <typename M>
bool same_values(const M& x, const M& y) {
  const double* a = x.data();
  const double* b = y.data();
  for (int i = 0; i < static_cast<int>(M::SizeAtCompileTime); ++i) {
    if (!(a[i] == b[i])) return false;
  }
  return true;
}

}  // namespace

template <int NX, int NU, int NR>
bool CondensedStageQp<NX, NU, NR>::condense(const Problem& p) noexcept {
  condensed_ = false;
  if (p.horizon() != n_ || !p.r.allFinite() || !p.r_delta.allFinite()) return false;
  // Reduced copies, and the unreachable structure checked exactly (isZero(0.0) is false for NaN).
  bool ok = true;
  for (int k = 0; k < n_; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    ok = ok && p.a[ku].allFinite() && p.b[ku].allFinite();
    if constexpr (kNy > 0) {
      ok = ok && p.a[ku].template bottomLeftCorner<kNy, NR>().isZero(0.0) &&
           p.b[ku].template bottomRows<kNy>().isZero(0.0);
    }
    ar_[ku] = p.a[ku].template topLeftCorner<NR, NR>();
    br_[ku] = p.b[ku].template topRows<NR>();
    arp_[ku] = k > 0 && same_values(ar_[ku], *arp_[ku - 1]) ? arp_[ku - 1] : &ar_[ku];
    brp_[ku] = k > 0 && same_values(br_[ku], *brp_[ku - 1]) ? brp_[ku - 1] : &br_[ku];
  }
  for (int k = 1; k <= n_; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    ok = ok && p.q[ku].allFinite();
    if constexpr (kNy > 0) {
      ok = ok && p.q[ku].template bottomRows<kNy>().isZero(0.0) &&
           p.q[ku].template rightCols<kNy>().isZero(0.0);
    }
    qr_[ku] = p.q[ku].template topLeftCorner<NR, NR>();
    qrp_[ku] = k > 1 && same_values(qr_[ku], *qrp_[ku - 1]) ? qrp_[ku - 1] : &qr_[ku];
  }
  if (!ok) return false;
  // Cost-to-go W_m and S_m = B_m' W_m+1, backwards. Fixed-size products as lazy
  // (coefficient-based) ones: Eigen's blocked GEMM is several times slower at these sizes.
  RMatrix w = *qrp_[static_cast<std::size_t>(n_)];
  RMatrix wa, awa;
  for (int m = n_ - 1; m >= 0; --m) {
    const auto mu = static_cast<std::size_t>(m);
    s_.template block<NU, NR>(0, NR * m).noalias() = (*brp_[mu]).transpose().lazyProduct(w);
    if (m == 0) break;
    wa.noalias() = w.lazyProduct(*arp_[mu]);
    awa.noalias() = (*arp_[mu]).transpose().lazyProduct(wa);
    w = (*qrp_[mu]) + 0.5 * (awa + awa.transpose());
  }
  // H_m,j = S_m Gamma_m+1,j with Gamma_m+1,j = A_m Gamma_m,j carried forward from B_j.
  RInputMatrix gk, gn;
  Eigen::Matrix<double, NU, NU> blk;
  for (int j = 0; j < n_; ++j) {
    gk = *brp_[static_cast<std::size_t>(j)];
    blk.noalias() = s_.template block<NU, NR>(0, NR * j).lazyProduct(gk);
    h_.template block<NU, NU>(NU * j, NU * j) = 0.5 * (blk + blk.transpose()) + p.r;
    for (int m = j + 1; m < n_; ++m) {
      gn.noalias() = arp_[static_cast<std::size_t>(m)]->lazyProduct(gk);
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

template <int NX, int NU, int NR>
QpStatus CondensedStageQp<NX, NU, NR>::solve(const Problem& p, bool warm_start) noexcept {
  BoxActiveSet& core = qp_.active_set();
  if (!condensed_ || p.horizon() != n_ || p.lb.size() != NU * n_ || p.ub.size() != NU * n_) {
    return core.reject(QpStatus::kNumericalFailure);
  }
  if (!p.x0.allFinite() || !p.c.allFinite() || !p.ql.rightCols(n_).allFinite() ||
      !p.rl.allFinite()) {
    return core.reject(QpStatus::kNumericalFailure);
  }
  // Free response f of the reachable states (U = 0); the unreachable ones y follow their own
  // dynamics and enter through A_ry y_k (they carry no cost).
  f_.col(0) = p.x0.template head<NR>();
  RVector t;
  if constexpr (kNy > 0) {
    if (!p.ql.template bottomRows<kNy>().rightCols(n_).isZero(0.0)) {
      return core.reject(QpStatus::kNumericalFailure);
    }
    Eigen::Matrix<double, kNy, 1> y = p.x0.template tail<kNy>(), yn;
    for (int k = 0; k < n_; ++k) {
      const auto& a = p.a[static_cast<std::size_t>(k)];
      t.noalias() = arp_[static_cast<std::size_t>(k)]->lazyProduct(f_.col(k));
      t.noalias() += a.template topRightCorner<NR, kNy>().lazyProduct(y);
      yn.noalias() = a.template bottomRightCorner<kNy, kNy>().lazyProduct(y);
      y = yn + p.c.col(k).template tail<kNy>();
      f_.col(k + 1) = t + p.c.col(k).template head<NR>();
    }
  } else {
    for (int k = 0; k < n_; ++k) {
      t.noalias() = arp_[static_cast<std::size_t>(k)]->lazyProduct(f_.col(k));
      f_.col(k + 1) = t + p.c.col(k);
    }
  }
  // Adjoint: lambda_N = Q_N f_N + q_N, g_k = r_k + B_k' lambda_k+1,
  // lambda_k = Q_k f_k + q_k + A_k' lambda_k+1.
  RVector lam = p.ql.col(n_).template head<NR>();
  lam.noalias() += qrp_[static_cast<std::size_t>(n_)]->lazyProduct(f_.col(n_));
  RVector next;
  Eigen::Matrix<double, NU, 1> gk;
  for (int k = n_ - 1; k >= 0; --k) {
    const auto ku = static_cast<std::size_t>(k);
    gk = p.rl.col(k);
    gk.noalias() += (*brp_[ku]).transpose().lazyProduct(lam);
    g_.template segment<NU>(NU * k) = gk;
    if (k == 0) break;
    next = p.ql.col(k).template head<NR>();
    next.noalias() += (*qrp_[ku]).lazyProduct(f_.col(k));
    next.noalias() += (*arp_[ku]).transpose().lazyProduct(lam);
    lam = next;
  }
  return qp_.solve(g_, p.lb, p.ub, warm_start);
}

template <int NX, int NU, int NR>
const typename CondensedStageQp<NX, NU, NR>::StateTrajectory& CondensedStageQp<NX, NU, NR>::states(
    const Problem& p) noexcept {
  const Eigen::VectorXd& u = qp_.solution();
  xs_.col(0) = p.x0;
  typename Problem::StateVector t;
  for (int k = 0; k < n_; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    t.noalias() = p.a[ku] * xs_.col(k);
    t.noalias() += p.b[ku] * u.template segment<NU>(NU * k);
    xs_.col(k + 1) = t + p.c.col(k);
  }
  return xs_;
}

template class CondensedStageQp<8, 3>;
template class CondensedStageQp<9, 3>;
template class CondensedStageQp<9, 3, 8>;

}  // namespace mavmpc
