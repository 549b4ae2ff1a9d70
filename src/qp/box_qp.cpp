#include "mavmpc/qp/box_qp.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "mavmpc/core/config_error.hpp"

namespace mavmpc {
namespace {
// Cap on the primal-dual passes before the primal active-set phase takes over.
constexpr int kMaxPrimalDualPasses = 12;

// In-place lower Cholesky factor (H = L L'), left-looking: column j is updated by one
// matrix-vector product with the columns already done. For the sizes of a condensed MPC QP
// (tens of variables) this is about 1.7x faster than Eigen's blocked LLT, whose small panel
// updates cost more than they save. Returns false unless H is numerically positive definite.
bool cholesky_in_place(Eigen::MatrixXd& a) noexcept {
  const Eigen::Index n = a.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::Index m = n - j;
    if (j > 0) {
      a.col(j).tail(m).noalias() -= a.block(j, 0, m, j) * a.row(j).head(j).transpose();
    }
    const double pivot = a(j, j);
    if (!(pivot > 0.0) || !std::isfinite(pivot)) return false;
    const double d = std::sqrt(pivot);
    a(j, j) = d;
    a.col(j).tail(m - 1) /= d;
  }
  return true;
}
}  // namespace

const char* to_string(QpStatus s) {
  switch (s) {
    case QpStatus::kOptimal:
      return "optimal";
    case QpStatus::kIterationLimit:
      return "iteration_limit";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kNumericalFailure:
      return "numerical_failure";
  }
  return "unknown";
}

void BoxQpSettings::validate(const std::string& where) const {
  require_in_range(where, "max_iterations", max_iterations, Range::closed(0, 1e6));
  require_in_range(where, "tolerance", tolerance, Range::open_closed(0.0, 1.0));
}

BoxQpSolver::BoxQpSolver(int n, const BoxQpSettings& settings) : n_(n), settings_(settings) {
  require_in_range("box_qp", "n", n, Range::closed(1, 1e5));
  settings_.validate();
  h_ = Eigen::MatrixXd::Zero(n, n);
  hinv_ = Eigen::MatrixXd::Zero(n, n);
  chol_ = Eigen::MatrixXd::Zero(n, n);
  hinv_ready_.assign(static_cast<std::size_t>(n), 0);
  x_ = Eigen::VectorXd::Zero(n);
  y_ = Eigen::VectorXd::Zero(n);
  ug_ = Eigen::VectorXd::Zero(n);
  xs_ = Eigen::VectorXd::Zero(n);
  lam_ = Eigen::VectorXd::Zero(n);
  tmp_ = Eigen::VectorXd::Zero(n);
  l_ = Eigen::MatrixXd::Zero(n, n);
  rhs_ = Eigen::MatrixXd::Zero(n, n);
  rhs_index_.assign(static_cast<std::size_t>(n), 0);
  wlist_.reserve(static_cast<std::size_t>(n));
  drop_.assign(static_cast<std::size_t>(n), 0);
  state_.assign(static_cast<std::size_t>(n), BoundState::kFree);
}

bool BoxQpSolver::set_hessian(const Eigen::Ref<const Eigen::MatrixXd>& h, HessianUse use) noexcept {
  full_inverse_ = false;
  hessian_ok_ = false;
  factor_valid_ = false;
  if (h.rows() != n_ || h.cols() != n_) return false;
  // The lower triangle (column by column: contiguous) into H and the factor's workspace, then
  // mirrored into H's upper triangle for the products of the solve.
  for (int j = 0; j < n_; ++j) {
    const auto lower = h.col(j).tail(n_ - j);
    if (!lower.allFinite()) return false;
    h_.col(j).tail(n_ - j) = lower;
    chol_.col(j).tail(n_ - j) = lower;
  }
  h_.triangularView<Eigen::StrictlyUpper>() = h.transpose();
  // Factor once (cholesky_in_place reads only the lower triangle); columns of H^-1 follow
  // lazily (hinv_column).
  if (!cholesky_in_place(chol_)) return false;
  const double min_pivot = chol_.diagonal().minCoeff();
  const double max_pivot = chol_.diagonal().maxCoeff();
  if (!(min_pivot > 1e-8 * max_pivot)) return false;  // condition number beyond ~1e16
  std::fill(hinv_ready_.begin(), hinv_ready_.end(), 0);
  if (use == HessianUse::kConstant) {
    hinv_.setIdentity();
    chol_.triangularView<Eigen::Lower>().solveInPlace(hinv_);
    chol_.triangularView<Eigen::Lower>().adjoint().solveInPlace(hinv_);
    for (int j = 0; j < n_; ++j) {  // exactly symmetric, so (H^-1)_WW is too
      for (int i = j + 1; i < n_; ++i)
        hinv_(i, j) = hinv_(j, i) = 0.5 * (hinv_(i, j) + hinv_(j, i));
    }
    std::fill(hinv_ready_.begin(), hinv_ready_.end(), 1);
    full_inverse_ = true;
  }
  // The warm start's bounds are the likely working set of the next solve: their columns are
  // computed here, in the preparation, rather than during the (latency-critical) solve, with
  // one multi-right-hand-side solve when there are several (1.6x faster per column at 6).
  if (!full_inverse_) {
    int k = 0;
    for (int i = 0; i < n_; ++i) {
      if (state_[static_cast<std::size_t>(i)] == BoundState::kFree) continue;
      rhs_.col(k).setZero();
      rhs_(i, k) = 1.0;
      rhs_index_[static_cast<std::size_t>(k++)] = i;
    }
    if (k == 1) {
      hinv_column(rhs_index_[0]);
    } else if (k > 1) {
      auto block = rhs_.leftCols(k);
      chol_.triangularView<Eigen::Lower>().solveInPlace(block);
      chol_.triangularView<Eigen::Lower>().adjoint().solveInPlace(block);
      for (int q = 0; q < k; ++q) {
        const int i = rhs_index_[static_cast<std::size_t>(q)];
        hinv_.col(i) = block.col(q);
        hinv_ready_[static_cast<std::size_t>(i)] = 1;
      }
    }
  }
  wlist_.clear();
  hessian_ok_ = true;
  return true;
}

const double* BoxQpSolver::hinv_column(int j) const noexcept {
  if (hinv_ready_[static_cast<std::size_t>(j)] == 0) {
    // L y = e_j leaves y_0..j-1 = 0: only the trailing block takes part in the forward solve.
    auto col = hinv_.col(j);
    col.setZero();
    col[j] = 1.0;
    const int m = n_ - j;
    chol_.bottomRightCorner(m, m).triangularView<Eigen::Lower>().solveInPlace(col.tail(m));
    chol_.triangularView<Eigen::Lower>().adjoint().solveInPlace(col);
    hinv_ready_[static_cast<std::size_t>(j)] = 1;
  }
  return hinv_.col(j).data();
}

void BoxQpSolver::shift_warm_start(int block, int steps) noexcept {
  if (block <= 0 || steps <= 0 || n_ % block != 0) return;
  factor_valid_ = false;
  const long shift = static_cast<long>(block) * steps;
  for (int i = 0; i < n_; ++i) {
    long src = i + shift;
    if (src >= n_) src = n_ - block + (i % block);
    state_[static_cast<std::size_t>(i)] = state_[static_cast<std::size_t>(src)];
  }
}

void BoxQpSolver::reset_warm_start() noexcept {
  std::fill(state_.begin(), state_.end(), BoundState::kFree);
  wlist_.clear();
  factor_valid_ = false;
}

double BoxQpSolver::bound_value(int var, const Eigen::Ref<const Eigen::VectorXd>& lb,
                                const Eigen::Ref<const Eigen::VectorXd>& ub) const noexcept {
  return state_[static_cast<std::size_t>(var)] == BoundState::kUpper ? ub[var] : lb[var];
}

bool BoxQpSolver::append_to_working_set(int var, BoundState side) noexcept {
  // New row of the Schur factor: L l = (H^-1)_{W,var}, pivot sqrt((H^-1)_{var,var} - l'l).
  const int m = static_cast<int>(wlist_.size());
  const double* h_var = hinv_column(var);  // column var of H^-1 = row var (symmetric)
  for (int j = 0; j < m; ++j) tmp_[j] = h_var[wlist_[static_cast<std::size_t>(j)]];
  if (m > 0) {
    l_.topLeftCorner(m, m).triangularView<Eigen::Lower>().solveInPlace(tmp_.head(m));
  }
  const double diag = h_var[var];
  const double d = diag - tmp_.head(m).squaredNorm();
  if (!(d > 1e-13 * diag)) return false;
  for (int j = 0; j < m; ++j) l_(m, j) = tmp_[j];
  l_(m, m) = std::sqrt(d);
  wlist_.push_back(var);  // capacity n reserved in the constructor: no allocation
  state_[static_cast<std::size_t>(var)] = side;
  return true;
}

void BoxQpSolver::remove_from_working_set(int pos) noexcept {
  // Deleting row/column pos of S = L L': the rows below lose their entry in column pos, which
  // returns as a rank-one update of the trailing factor.
  const int m = static_cast<int>(wlist_.size());
  const int r = m - 1 - pos;
  tmp_.head(r) = l_.col(pos).segment(pos + 1, r);
  for (int c = 0; c < pos; ++c) {
    for (int row = pos + 1; row < m; ++row) l_(row - 1, c) = l_(row, c);
  }
  for (int c = pos + 1; c < m; ++c) {
    for (int row = c; row < m; ++row) l_(row - 1, c - 1) = l_(row, c);
  }
  for (int i = 0; i < r; ++i) {
    const int k = pos + i;
    const double a = l_(k, k);
    const double b = tmp_[i];
    const double rr = std::hypot(a, b);
    const double c = rr / a;
    const double s = b / a;
    l_(k, k) = rr;
    const int rest = r - i - 1;
    if (rest > 0) {
      auto col = l_.col(k).segment(k + 1, rest);
      auto xv = tmp_.segment(i + 1, rest);
      col = (col + s * xv) / c;
      xv = c * xv - s * col;
    }
  }
  state_[static_cast<std::size_t>(wlist_[static_cast<std::size_t>(pos)])] = BoundState::kFree;
  wlist_.erase(wlist_.begin() + pos);
}

void BoxQpSolver::solve_subproblem(const Eigen::Ref<const Eigen::VectorXd>& lb,
                                   const Eigen::Ref<const Eigen::VectorXd>& ub) noexcept {
  // U = -H^-1 (g + E' lam) with E U = b:  S lam = (-H^-1 g)_W - b_W,  S = (H^-1)_WW.
  const int m = static_cast<int>(wlist_.size());
  for (int j = 0; j < m; ++j) {
    const int var = wlist_[static_cast<std::size_t>(j)];
    lam_[j] = ug_[var] - bound_value(var, lb, ub);
  }
  if (m > 0) {
    const auto lm = l_.topLeftCorner(m, m);
    lm.triangularView<Eigen::Lower>().solveInPlace(lam_.head(m));
    lm.triangularView<Eigen::Lower>().adjoint().solveInPlace(lam_.head(m));
  }
  xs_ = ug_;
  for (int j = 0; j < m; ++j) {
    const int w = wlist_[static_cast<std::size_t>(j)];
    xs_.noalias() -= lam_[j] * Eigen::Map<const Eigen::VectorXd>(hinv_column(w), n_);
  }
  for (int j = 0; j < m; ++j) {
    const int var = wlist_[static_cast<std::size_t>(j)];
    xs_[var] = bound_value(var, lb, ub);
  }
}

QpStatus BoxQpSolver::solve(const Eigen::Ref<const Eigen::VectorXd>& g,
                            const Eigen::Ref<const Eigen::VectorXd>& lb,
                            const Eigen::Ref<const Eigen::VectorXd>& ub, bool warm_start) noexcept {
  info_ = BoxQpInfo{};
  if (!hessian_ok_ || g.size() != n_ || lb.size() != n_ || ub.size() != n_) {
    info_.status = QpStatus::kNumericalFailure;
    return info_.status;
  }
  double g_norm = 0.0;
  for (int i = 0; i < n_; ++i) {
    if (!std::isfinite(g[i]) || std::isnan(lb[i]) || std::isnan(ub[i])) {
      info_.status = QpStatus::kNumericalFailure;
      return info_.status;
    }
    g_norm = std::max(g_norm, std::abs(g[i]));
  }
  for (int i = 0; i < n_; ++i) {
    if (lb[i] > ub[i] || lb[i] == std::numeric_limits<double>::infinity() ||
        ub[i] == -std::numeric_limits<double>::infinity()) {
      info_.status = QpStatus::kInfeasible;
      return info_.status;
    }
  }
  const double dual_tol = settings_.tolerance * (1.0 + g_norm);

  // Unconstrained minimiser -H^-1 g: a product with the explicit inverse when there is one,
  // else two triangular solves with the stored factor.
  if (full_inverse_) {
    ug_.noalias() = hinv_ * g;
    ug_ = -ug_;
  } else {
    ug_ = -g;
    chol_.triangularView<Eigen::Lower>().solveInPlace(ug_);
    chol_.triangularView<Eigen::Lower>().adjoint().solveInPlace(ug_);
  }

  // Initial working set: fixed variables always, plus the warm start's bounds. When the warm
  // start is the unshifted previous working set, its Schur factor is still valid and reused.
  bool reuse = warm_start && factor_valid_;
  for (int i = 0; i < n_ && reuse; ++i) {
    const BoundState s = state_[static_cast<std::size_t>(i)];
    reuse = !(lb[i] == ub[i] && s == BoundState::kFree) &&
            !(s == BoundState::kLower && !std::isfinite(lb[i])) &&
            !(s == BoundState::kUpper && !std::isfinite(ub[i]));
  }
  factor_valid_ = false;
  if (!reuse) {
    wlist_.clear();
    for (int i = 0; i < n_; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      BoundState s = warm_start ? state_[iu] : BoundState::kFree;
      const bool fixed = lb[i] == ub[i];
      if (fixed) s = BoundState::kLower;
      if (s == BoundState::kLower && !std::isfinite(lb[i])) s = BoundState::kFree;
      if (s == BoundState::kUpper && !std::isfinite(ub[i])) s = BoundState::kFree;
      state_[iu] = BoundState::kFree;
      if (s != BoundState::kFree && !append_to_working_set(i, s) && fixed) {
        return finish(QpStatus::kNumericalFailure, g, lb, ub);
      }
    }
  }
  // Phase 1, primal-dual active-set passes (Hintermueller, Ito, Kunisch 2002): solve the
  // subproblem, then at once add every violated bound and drop every bound whose multiplier has
  // the wrong sign. From a good warm start this ends after one pass; from a cold start it usually
  // needs a handful instead of one pass per active bound. It can cycle, so it is capped and the
  // primal active-set loop below (monotone, finite) finishes the job.
  int passes = 0;
  while (true) {
    solve_subproblem(lb, ub);
    ++passes;
    const int m = static_cast<int>(wlist_.size());
    int n_drop = 0;
    for (int j = 0; j < m; ++j) {
      const int var = wlist_[static_cast<std::size_t>(j)];
      if (lb[var] == ub[var]) continue;
      const double v =
          state_[static_cast<std::size_t>(var)] == BoundState::kLower ? lam_[j] : -lam_[j];
      if (v > dual_tol) drop_[static_cast<std::size_t>(n_drop++)] = j;
    }
    bool any_add = false;
    for (int i = 0; i < n_ && !any_add; ++i) {
      any_add = state_[static_cast<std::size_t>(i)] == BoundState::kFree &&
                (xs_[i] < lb[i] || xs_[i] > ub[i]);
    }
    if (n_drop == 0 && !any_add) {
      x_ = xs_;  // feasible, and the multipliers have the right signs: KKT point
      info_.iterations += passes - 1;
      return finish(QpStatus::kOptimal, g, lb, ub);
    }
    const bool stop = passes > kMaxPrimalDualPasses ||
                      info_.iterations + passes > settings_.max_iterations || out_of_time();
    if (stop) {
      // Keep the additions only (the primal phase needs x_W at its bounds, which holds).
      n_drop = 0;
    }
    for (int d = n_drop - 1; d >= 0; --d) {
      remove_from_working_set(drop_[static_cast<std::size_t>(d)]);
      ++info_.working_set_changes;
    }
    for (int i = 0; i < n_; ++i) {
      if (state_[static_cast<std::size_t>(i)] != BoundState::kFree) continue;
      const BoundState side = xs_[i] < lb[i]   ? BoundState::kLower
                              : xs_[i] > ub[i] ? BoundState::kUpper
                                               : BoundState::kFree;
      if (side == BoundState::kFree) continue;
      if (!append_to_working_set(i, side)) return finish(QpStatus::kNumericalFailure, g, lb, ub);
      ++info_.working_set_changes;
    }
    if (stop) break;
  }
  info_.iterations += passes - 1;  // the first subproblem solve is the starting point
  for (int i = 0; i < n_; ++i) {
    const BoundState s = state_[static_cast<std::size_t>(i)];
    x_[i] = s == BoundState::kFree ? std::clamp(xs_[i], lb[i], ub[i]) : bound_value(i, lb, ub);
  }

  while (info_.iterations < settings_.max_iterations && !out_of_time()) {
    solve_subproblem(lb, ub);
    ++info_.iterations;
    // Longest step towards the subproblem solution that stays in the box.
    double alpha = 1.0;
    int block = -1;
    BoundState block_side = BoundState::kFree;
    for (int i = 0; i < n_; ++i) {
      if (state_[static_cast<std::size_t>(i)] != BoundState::kFree) continue;
      const double p = xs_[i] - x_[i];
      if (p < 0.0 && xs_[i] < lb[i]) {
        const double a = std::max(0.0, (lb[i] - x_[i]) / p);
        if (a < alpha) {
          alpha = a;
          block = i;
          block_side = BoundState::kLower;
        }
      } else if (p > 0.0 && xs_[i] > ub[i]) {
        const double a = std::max(0.0, (ub[i] - x_[i]) / p);
        if (a < alpha) {
          alpha = a;
          block = i;
          block_side = BoundState::kUpper;
        }
      }
    }
    if (block >= 0) {
      for (int i = 0; i < n_; ++i) {
        if (state_[static_cast<std::size_t>(i)] == BoundState::kFree) {
          x_[i] = std::clamp(x_[i] + alpha * (xs_[i] - x_[i]), lb[i], ub[i]);
        }
      }
      if (!append_to_working_set(block, block_side)) {
        return finish(QpStatus::kNumericalFailure, g, lb, ub);
      }
      x_[block] = bound_value(block, lb, ub);
      ++info_.working_set_changes;
      continue;
    }
    x_ = xs_;
    // Full step: the iterate minimises over the working set. Drop the bound whose multiplier has
    // the most wrong sign (y = lam: y <= 0 at a lower bound, y >= 0 at an upper bound).
    double worst = dual_tol;
    int drop = -1;
    const int m = static_cast<int>(wlist_.size());
    for (int j = 0; j < m; ++j) {
      const int var = wlist_[static_cast<std::size_t>(j)];
      if (lb[var] == ub[var]) continue;
      const double v =
          state_[static_cast<std::size_t>(var)] == BoundState::kLower ? lam_[j] : -lam_[j];
      if (v > worst) {
        worst = v;
        drop = j;
      }
    }
    if (drop < 0) return finish(QpStatus::kOptimal, g, lb, ub);
    remove_from_working_set(drop);
    ++info_.working_set_changes;
  }
  return finish(QpStatus::kIterationLimit, g, lb, ub);
}

bool BoxQpSolver::out_of_time() noexcept {
  if (!has_deadline_ || std::chrono::steady_clock::now() < deadline_) return false;
  info_.deadline_reached = true;
  return true;
}

QpStatus BoxQpSolver::finish(QpStatus status, const Eigen::Ref<const Eigen::VectorXd>& g,
                             const Eigen::Ref<const Eigen::VectorXd>& lb,
                             const Eigen::Ref<const Eigen::VectorXd>& ub) noexcept {
  // Multipliers from the gradient at the returned point: y = -(H x + g) on the working set.
  tmp_.noalias() = h_ * x_;
  tmp_ += g;
  for (int i = 0; i < n_; ++i) {
    y_[i] = state_[static_cast<std::size_t>(i)] == BoundState::kFree ? 0.0 : -tmp_[i];
  }
  info_.status = status;
  info_.active_bounds = static_cast<int>(wlist_.size());
  if (status == QpStatus::kNumericalFailure) {
    info_.kkt_residual = 0.0;
    return status;
  }
  factor_valid_ = true;  // wlist_ and l_ agree: the next unshifted warm start reuses them
  // Same certificate as kkt_residual(), reusing the gradient in tmp_.
  double res = 0.0;
  for (int i = 0; i < n_; ++i) {
    res = std::max(res, std::abs(tmp_[i] + y_[i]));
    res = std::max(res, std::max(lb[i] - x_[i], x_[i] - ub[i]));
    if (lb[i] != ub[i]) {
      if (y_[i] < 0.0) res = std::max(res, -y_[i] * std::abs(x_[i] - lb[i]));
      if (y_[i] > 0.0) res = std::max(res, y_[i] * std::abs(ub[i] - x_[i]));
    }
  }
  info_.kkt_residual = res;
  return status;
}

double BoxQpSolver::kkt_residual(const Eigen::Ref<const Eigen::VectorXd>& g,
                                 const Eigen::Ref<const Eigen::VectorXd>& lb,
                                 const Eigen::Ref<const Eigen::VectorXd>& ub) const noexcept {
  double res = 0.0;
  for (int i = 0; i < n_; ++i) {
    const double stat = h_.col(i).dot(x_) + g[i] + y_[i];  // H symmetric
    res = std::max(res, std::abs(stat));
    res = std::max(res, std::max(lb[i] - x_[i], x_[i] - ub[i]));
    const double yl = std::max(0.0, -y_[i]);  // lower-bound multiplier
    const double yu = std::max(0.0, y_[i]);   // upper-bound multiplier
    if (lb[i] != ub[i]) {
      if (yl > 0.0) res = std::max(res, yl * std::abs(x_[i] - lb[i]));
      if (yu > 0.0) res = std::max(res, yu * std::abs(ub[i] - x_[i]));
    }
  }
  return res;
}

}  // namespace mavmpc
