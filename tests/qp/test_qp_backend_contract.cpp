// The contract of the one QP interface (StageQpSolver) over its two back-ends, on the same
// random stage-wise problems (StageQp): the condensed one (CondensedStageQp condenses the stage
// data, BoxQpSolver solves) and the stage-wise Riccati one (RiccatiBoxQp). Each case checks the
// back-end under test against the KKT conditions of the condensed problem built here,
// independently of both (so a wrong condensing fails), and against the other back-end: the
// active-set method is the same, so the answers, the working sets and the capped or interrupted
// iterates must agree, with and without the rate weight's coupling of neighbouring inputs.

#include <gtest/gtest.h>

#include <chrono>
#include <limits>
#include <memory>
#include <random>
#include <string>

#include "mavmpc/qp/stage_qp.hpp"
#include "mavmpc/qp/stage_qp_solver.hpp"
#include "qp/stage_problem.hpp"
#include "support/allocation_counter.hpp"

namespace mavmpc {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using Problem = test::StageProblem<9>;

enum class Backend { kCondensed, kRiccati };

Backend other(Backend b) {
  return b == Backend::kCondensed ? Backend::kRiccati : Backend::kCondensed;
}

QpMethod method_of(Backend b) {
  return b == Backend::kCondensed ? QpMethod::kCondensed : QpMethod::kRiccati;
}

// The test's stage data as the library's StageQp.
template <int NX>
void copy_matrices(const test::StageProblem<NX>& p, StageQp<NX, 3>* s) {
  s->r = p.r;
  s->r_delta = p.rd;
  for (int k = 0; k < p.n; ++k) {
    s->a[static_cast<std::size_t>(k)] = p.a[static_cast<std::size_t>(k)];
    s->b[static_cast<std::size_t>(k)] = p.b[static_cast<std::size_t>(k)];
  }
  for (int k = 0; k <= p.n; ++k)
    s->q[static_cast<std::size_t>(k)] = p.q[static_cast<std::size_t>(k)];
}
// (Same sizes: no allocation.)
template <int NX>
void copy_vectors(const test::StageProblem<NX>& p, StageQp<NX, 3>* s) {
  s->x0 = p.x0;
  s->c = p.c;
  s->ql = p.ql;
  s->rl = p.rl;
  s->lb = p.lb;
  s->ub = p.ub;
}

// StageQpSolver with one back-end on a stage-wise problem, and the problem's condensed form
// built by the test (outside the solves: it allocates).
class QpUnderTest {
 public:
  QpUnderTest(Backend backend, const Problem& p, const BoxQpSettings& settings)
      : sqp_(p.n, p.r, p.rd), solver_(method_of(backend), sqp_, settings, false) {}

  // New stage data (the condensed H and g are rebuilt).
  void load(const Problem& p) {
    p.condense(&h_, &g_);
    copy_matrices(p, &sqp_);
    copy_vectors(p, &sqp_);
    ASSERT_TRUE(solver_.prepare(sqp_));
  }
  QpStatus solve(const Problem& p, bool warm) {
    copy_vectors(p, &sqp_);
    return solver_.solve(sqp_, warm);
  }
  const VectorXd& solution() const { return solver_.solution(); }
  const VectorXd& multipliers() const { return solver_.multipliers(); }
  const BoxQpInfo& info() const { return solver_.info(); }
  const std::vector<BoundState>& working_set() const { return solver_.working_set(); }
  void shift_warm_start(int block, int steps) {
    solver_.active_set().shift_warm_start(block, steps);
  }
  void set_deadline(std::chrono::steady_clock::time_point t) {
    solver_.active_set().set_deadline(t);
  }
  const MatrixXd& h() const { return h_; }
  const VectorXd& g() const { return g_; }
  StageQpSolver<9, 3>& solver() { return solver_; }
  const StageQp<9, 3>& stage_qp() const { return sqp_; }

 private:
  StageQp<9, 3> sqp_;
  StageQpSolver<9, 3> solver_;
  MatrixXd h_;
  VectorXd g_;
};

// KKT violation of (x, y) for 1/2 x'Hx + g'x on lb <= x <= ub, relative to 1 + |g|: stationarity
// H x + g + y = 0, feasibility, multiplier signs (y <= 0 only at a lower bound, y >= 0 only at
// an upper bound) and complementarity.
double kkt_violation(const MatrixXd& h, const VectorXd& g, const Problem& p, const VectorXd& x,
                     const VectorXd& y) {
  const VectorXd stat = h * x + g + y;
  double v = stat.lpNorm<Eigen::Infinity>();
  for (int i = 0; i < x.size(); ++i) {
    v = std::max(v, std::max(p.lb[i] - x[i], x[i] - p.ub[i]));
    if (y[i] < 0.0) v = std::max(v, -y[i] * std::abs(x[i] - p.lb[i]));
    if (y[i] > 0.0) v = std::max(v, y[i] * std::abs(p.ub[i] - x[i]));
  }
  return v / (1.0 + g.lpNorm<Eigen::Infinity>());
}

double rel_diff(const VectorXd& a, const VectorXd& b) {
  return (a - b).lpNorm<Eigen::Infinity>() / (1.0 + b.lpNorm<Eigen::Infinity>());
}

bool within_bounds(const VectorXd& x, const Problem& p) {
  for (int i = 0; i < x.size(); ++i) {
    if (x[i] < p.lb[i] || x[i] > p.ub[i]) return false;
  }
  return true;
}

BoxQpSettings with_cap(int cap) {
  BoxQpSettings s;
  s.max_iterations = cap;
  return s;
}

class QpBackendContract : public ::testing::TestWithParam<Backend> {};

TEST_P(QpBackendContract, RandomProblemsMeetKktAndAgreeWithTheOtherBackend) {
  int with_active = 0;
  for (const int n : {20, 60}) {
    for (const bool rate : {false, true}) {
      std::mt19937 rng(static_cast<unsigned>(31 * n + rate));
      for (const double bound : {1e3, 1.0, 0.3}) {
        const Problem p = test::random_problem<9>(rng, n, rate, bound);
        QpUnderTest qp(GetParam(), p, with_cap(2000));
        QpUnderTest ref(other(GetParam()), p, with_cap(2000));
        qp.load(p);
        ref.load(p);
        ASSERT_EQ(qp.solve(p, false), QpStatus::kOptimal) << "n " << n << " bound " << bound;
        ASSERT_EQ(ref.solve(p, false), QpStatus::kOptimal);
        EXPECT_LT(kkt_violation(qp.h(), qp.g(), p, qp.solution(), qp.multipliers()), 1e-8);
        EXPECT_LT(qp.info().kkt_residual, 1e-8 * (1.0 + qp.g().lpNorm<Eigen::Infinity>()));
        EXPECT_LT(rel_diff(qp.solution(), ref.solution()), 1e-9);
        EXPECT_LT(rel_diff(qp.multipliers(), ref.multipliers()) /
                      (1.0 + qp.g().lpNorm<Eigen::Infinity>()),
                  1e-8);
        EXPECT_EQ(qp.info().active_bounds, ref.info().active_bounds);
        EXPECT_EQ(qp.working_set(), ref.working_set());
        with_active += qp.info().active_bounds > 0;
      }
    }
  }
  EXPECT_GE(with_active, 6);  // the tight bounds really exercise the working set
}

TEST_P(QpBackendContract, ActiveFixedAndInfiniteBoundsHoldExactly) {
  std::mt19937 rng(5);
  Problem p = test::random_problem<9>(rng, 30, true, 0.4);
  const double inf = std::numeric_limits<double>::infinity();
  p.lb[7] = p.ub[7] = 0.1;  // fixed
  p.lb[10] = -inf;          // one-sided
  p.ub[20] = inf;
  p.lb[30] = -inf;  // free
  p.ub[30] = inf;
  QpUnderTest qp(GetParam(), p, BoxQpSettings{});
  qp.load(p);
  ASSERT_EQ(qp.solve(p, false), QpStatus::kOptimal);
  EXPECT_LT(kkt_violation(qp.h(), qp.g(), p, qp.solution(), qp.multipliers()), 1e-8);
  EXPECT_EQ(qp.solution()[7], 0.1);
  EXPECT_EQ(qp.working_set()[30], BoundState::kFree);
  int active = 0;
  for (int i = 0; i < 3 * p.n; ++i) {
    const BoundState s = qp.working_set()[static_cast<std::size_t>(i)];
    if (s == BoundState::kLower) {
      EXPECT_EQ(qp.solution()[i], p.lb[i]) << i;
    } else if (s == BoundState::kUpper) {
      EXPECT_EQ(qp.solution()[i], p.ub[i]) << i;
    } else {
      EXPECT_EQ(qp.multipliers()[i], 0.0) << i;
    }
    active += s != BoundState::kFree;
  }
  EXPECT_GT(active, 3);
}

TEST_P(QpBackendContract, WarmStartsReuseTheWorkingSetAndGiveTheColdAnswer) {
  std::mt19937 rng(11);
  Problem p = test::random_problem<9>(rng, 40, true, 0.3);
  QpUnderTest qp(GetParam(), p, BoxQpSettings{});
  qp.load(p);
  ASSERT_EQ(qp.solve(p, false), QpStatus::kOptimal);
  ASSERT_GT(qp.info().active_bounds, 0);
  // Warm from the optimal working set: already optimal, no further subproblem.
  ASSERT_EQ(qp.solve(p, true), QpStatus::kOptimal);
  EXPECT_EQ(qp.info().iterations, 0);
  EXPECT_EQ(qp.info().working_set_changes, 0);
  // Receding-horizon use: shift by one stage, perturb x0, warm solve = cold solve.
  qp.shift_warm_start(3, 1);
  for (int i = 0; i < 9; ++i) p.x0[i] += 0.1;
  qp.load(p);
  ASSERT_EQ(qp.solve(p, true), QpStatus::kOptimal);
  const VectorXd warm = qp.solution();
  const int warm_changes = qp.info().working_set_changes;
  QpUnderTest cold(GetParam(), p, BoxQpSettings{});
  cold.load(p);
  ASSERT_EQ(cold.solve(p, false), QpStatus::kOptimal);
  EXPECT_LT(rel_diff(warm, cold.solution()), 1e-9);
  EXPECT_LE(warm_changes, cold.info().working_set_changes);
}

TEST_P(QpBackendContract, IterationCapReturnsTheSameFeasibleIterateOnBothBackends) {
  std::mt19937 rng(9);
  const Problem p = test::random_problem<9>(rng, 40, false, 0.2);
  int capped = 0;
  for (int cap = 0; cap <= 3; ++cap) {
    QpUnderTest qp(GetParam(), p, with_cap(cap));
    QpUnderTest ref(other(GetParam()), p, with_cap(cap));
    qp.load(p);
    ref.load(p);
    const QpStatus s = qp.solve(p, false);
    ASSERT_EQ(s, ref.solve(p, false)) << "cap " << cap;
    capped += s == QpStatus::kIterationLimit;
    EXPECT_LE(qp.info().iterations, cap);
    EXPECT_TRUE(within_bounds(qp.solution(), p));
    EXPECT_LT(rel_diff(qp.solution(), ref.solution()), 1e-9) << "cap " << cap;
  }
  EXPECT_GE(capped, 2);  // the small caps really stop the method
}

TEST_P(QpBackendContract, PassedDeadlineStopsAfterTheFirstSubproblem) {
  std::mt19937 rng(13);
  const Problem p = test::random_problem<9>(rng, 40, true, 0.2);
  QpUnderTest qp(GetParam(), p, BoxQpSettings{});
  qp.load(p);
  qp.set_deadline(std::chrono::steady_clock::now() - std::chrono::seconds(1));
  ASSERT_EQ(qp.solve(p, false), QpStatus::kIterationLimit);
  EXPECT_TRUE(qp.info().deadline_reached);
  EXPECT_EQ(qp.info().iterations, 0);
  EXPECT_TRUE(within_bounds(qp.solution(), p));
  // The same point as the iteration cap 0 (the projected first subproblem solution).
  QpUnderTest capped(GetParam(), p, with_cap(0));
  capped.load(p);
  ASSERT_EQ(capped.solve(p, false), QpStatus::kIterationLimit);
  EXPECT_EQ(qp.solution(), capped.solution());
}

TEST_P(QpBackendContract, SolvesAllocateNothing) {
  std::mt19937 rng(17);
  const Problem p = test::random_problem<9>(rng, 40, true, 0.3);
  QpUnderTest qp(GetParam(), p, BoxQpSettings{});
  qp.load(p);
  QpStatus cold = QpStatus::kNumericalFailure, warm = cold;
  long count = 0;
  {
    test::AllocationScope scope;
    cold = qp.solve(p, false);
    qp.shift_warm_start(3, 1);
    warm = qp.solve(p, true);
    qp.set_deadline(std::chrono::steady_clock::now() - std::chrono::seconds(1));
    qp.solve(p, false);
    count = scope.count();
  }
  EXPECT_EQ(cold, QpStatus::kOptimal);
  EXPECT_EQ(warm, QpStatus::kOptimal);
  EXPECT_EQ(count, 0);
}

// A NaN or an infinity in any stage vector, at the first, a middle or the last stage, is a
// numerical failure (the condensed back-end relies on it reaching g); the next good solve is
// optimal again.
TEST_P(QpBackendContract, NonFiniteStageVectorsAreANumericalFailure) {
  std::mt19937 rng(23);
  const Problem good = test::random_problem<9>(rng, 12, true, 0.3);
  QpUnderTest qp(GetParam(), good, BoxQpSettings{});
  qp.load(good);
  const double bad_values[] = {std::numeric_limits<double>::quiet_NaN(),
                               std::numeric_limits<double>::infinity()};
  int cases = 0;
  for (double bad : bad_values) {
    for (int stage : {0, 5, good.n - 1}) {
      for (int which = 0; which < 4; ++which) {
        Problem p = good;
        const int row = stage % 3;
        if (which == 0) p.x0[row] = bad;             // only one x_0: stage is ignored
        if (which == 1) p.c(row, stage) = bad;       // c_k, k < N
        if (which == 2) p.ql(row, stage + 1) = bad;  // q_k, k = 1..N
        if (which == 3) p.rl(row, stage) = bad;      // r_k, k < N
        EXPECT_EQ(qp.solve(p, false), QpStatus::kNumericalFailure)
            << "vector " << which << ", stage " << stage << ", value " << bad;
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 24);
  EXPECT_EQ(qp.solve(good, false), QpStatus::kOptimal);
}

// The same for the stage matrices: prepare() fails, or else the solve is a numerical failure
// (the condensed back-end: A_0 reaches g only, every other matrix H).
TEST_P(QpBackendContract, NonFiniteStageMatricesAreRejected) {
  std::mt19937 rng(29);
  const Problem good = test::random_problem<9>(rng, 12, true, 0.3);
  int cases = 0;
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    for (int stage : {0, 5, good.n - 1}) {
      for (int which = 0; which < 3; ++which) {
        Problem p = good;
        const auto k = static_cast<std::size_t>(stage);
        if (which == 0) p.a[k](1, 2) = bad;
        if (which == 1) p.b[k](2, 1) = bad;
        if (which == 2) p.q[k + 1](3, 3) = bad;
        StageQp<9, 3> sqp(p.n, p.r, p.rd);
        copy_matrices(p, &sqp);
        copy_vectors(p, &sqp);
        StageQpSolver<9, 3> solver(method_of(GetParam()), sqp, BoxQpSettings{}, false);
        const bool prepared = solver.prepare(sqp);
        if (prepared) {
          EXPECT_EQ(solver.solve(sqp, false), QpStatus::kNumericalFailure)
              << "matrix " << which << ", stage " << stage << ", value " << bad;
        }
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 18);
}

TEST(QpBackendContract, CondensedBackendCondensesAsTheIndependentForm) {
  // H and g of CondensedStageQp against Gamma' Qbar Gamma + Rbar built from scratch, with and
  // without the rate weight: a wrong block, sign or free response fails here.
  for (const bool rate : {false, true}) {
    std::mt19937 rng(rate ? 3 : 4);
    const Problem p = test::random_problem<9>(rng, 25, rate, 0.5);
    QpUnderTest qp(Backend::kCondensed, p, BoxQpSettings{});
    qp.load(p);
    ASSERT_EQ(qp.solve(p, false), QpStatus::kOptimal);
    const MatrixXd& h = qp.solver().condensed_hessian();
    const VectorXd& g = qp.solver().condensed_gradient();
    ASSERT_EQ(h.rows(), 75);
    EXPECT_LT((h - qp.h()).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + qp.h().cwiseAbs().maxCoeff()));
    EXPECT_LT(rel_diff(g, qp.g()), 1e-12);
    // The states of the solution are its simulation through the stage dynamics.
    const auto& xs = qp.solver().states(qp.stage_qp());
    VectorXd x = p.x0;
    for (int k = 0; k < p.n; ++k) {
      x = p.a[static_cast<std::size_t>(k)] * x +
          p.b[static_cast<std::size_t>(k)] * qp.solution().segment<3>(3 * k) + p.c.col(k);
      EXPECT_LT((xs.col(k + 1) - x).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + x.cwiseAbs().maxCoeff()));
    }
  }
}

TEST(QpBackendContract, UnreachableStatesGiveTheSameSolutionOnBothBackends) {
  // The NMPC's structure (NR = 8 of 9 states reached): both back-ends on the reduced states,
  // against each other and against the full condensed form, cold and warm after a shift.
  for (const bool rate : {false, true}) {
    std::mt19937 rng(rate ? 21 : 22);
    test::StageProblem<9> p =
        test::unreachable_last_state(test::random_problem<9>(rng, 30, rate, 0.3));
    MatrixXd h;
    VectorXd g;
    p.condense(&h, &g);
    StageQp<9, 3> sc(p.n, p.r, p.rd), sr(p.n, p.r, p.rd);
    StageQpSolver<9, 3, 8> cond(QpMethod::kCondensed, sc, BoxQpSettings{}, false);
    StageQpSolver<9, 3, 8> ric(QpMethod::kRiccati, sr, BoxQpSettings{}, false);
    for (int round = 0; round < 2; ++round) {
      copy_matrices(p, &sc);
      copy_matrices(p, &sr);
      copy_vectors(p, &sc);
      copy_vectors(p, &sr);
      ASSERT_TRUE(cond.prepare(sc));
      ASSERT_TRUE(ric.prepare(sr));
      const bool warm = round > 0;
      ASSERT_EQ(cond.solve(sc, warm), QpStatus::kOptimal);
      ASSERT_EQ(ric.solve(sr, warm), QpStatus::kOptimal);
      EXPECT_LT((cond.condensed_hessian() - h).cwiseAbs().maxCoeff(),
                1e-12 * (1.0 + h.cwiseAbs().maxCoeff()));
      EXPECT_LT(rel_diff(cond.condensed_gradient(), g), 1e-12);
      EXPECT_LT(rel_diff(cond.solution(), ric.solution()), 1e-9);
      EXPECT_EQ(cond.working_set(), ric.working_set());
      EXPECT_GT(cond.info().active_bounds, 0);
      const MatrixXd xc = cond.states(sc), xr = ric.states(sr);
      EXPECT_LT((xc - xr).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + xr.cwiseAbs().maxCoeff()));
      // Next round: a receding-horizon shift and a new x_0 (the unreachable state too).
      cond.active_set().shift_warm_start(3, 1);
      ric.active_set().shift_warm_start(3, 1);
      for (int i = 0; i < 9; ++i) p.x0[i] += 0.05 * (i + 1);
      p.condense(&h, &g);
    }
  }
}

TEST(QpBackendContract, BrokenUnreachableStructureIsANumericalFailureOnBothBackends) {
  std::mt19937 rng(23);
  test::StageProblem<9> p =
      test::unreachable_last_state(test::random_problem<9>(rng, 10, true, 0.3));
  p.b[3](8, 1) = 0.1;  // the input reaches the "unreachable" state
  for (const QpMethod m : {QpMethod::kCondensed, QpMethod::kRiccati}) {
    StageQp<9, 3> s(p.n, p.r, p.rd);
    StageQpSolver<9, 3, 8> qp(m, s, BoxQpSettings{}, false);
    copy_matrices(p, &s);
    copy_vectors(p, &s);
    qp.prepare(s);
    EXPECT_EQ(qp.solve(s, false), QpStatus::kNumericalFailure) << to_string(m);
  }
}

std::string backend_name(const ::testing::TestParamInfo<Backend>& info) {
  return info.param == Backend::kCondensed ? "Condensed" : "Riccati";
}

INSTANTIATE_TEST_SUITE_P(Backends, QpBackendContract,
                         ::testing::Values(Backend::kCondensed, Backend::kRiccati), backend_name);

}  // namespace
}  // namespace mavmpc
