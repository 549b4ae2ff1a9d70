// Box-QP solver: KKT certificates on random, degenerate, saturated and unconstrained problems,
// brute-force enumeration on small ones, warm starts, iteration cap and failure statuses.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <random>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/qp/box_qp.hpp"

namespace mavmpc {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Problem {
  MatrixXd h;
  VectorXd g, lb, ub;
  VectorXd x_star;  // known optimum if has_star
  bool has_star = false;
};

MatrixXd random_spd(std::mt19937& rng, int n, double cond_exp) {
  std::normal_distribution<double> nd(0.0, 1.0);
  MatrixXd m(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m(i, j) = nd(rng);
  // Random orthogonal basis and eigenvalues spread over 10^cond_exp.
  Eigen::HouseholderQR<MatrixXd> qr(m);
  const MatrixXd q = qr.householderQ();
  VectorXd eig(n);
  std::uniform_real_distribution<double> ud(0.0, 1.0);
  for (int i = 0; i < n; ++i) eig[i] = std::pow(10.0, cond_exp * ud(rng));
  MatrixXd h = q * eig.asDiagonal() * q.transpose();
  return 0.5 * (h + h.transpose());
}

// Builds a problem with a prescribed optimum: choose x* and y* satisfying the KKT sign rules,
// then g = -H x* - y*. kind: 0 generic, 1 degenerate (lb == ub, zero multipliers at bounds),
// 2 fully saturated, 3 unconstrained (optimum strictly inside loose bounds).
Problem make_problem(std::mt19937& rng, int n, int kind) {
  std::uniform_real_distribution<double> ud(0.0, 1.0);
  Problem p;
  p.h = random_spd(rng, n, kind == 1 ? 6.0 : 3.0);
  p.lb.resize(n);
  p.ub.resize(n);
  p.x_star.resize(n);
  VectorXd y = VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    p.lb[i] = -0.1 - 2.0 * ud(rng);
    p.ub[i] = 0.1 + 2.0 * ud(rng);
    const double r = ud(rng);
    const double mult = 0.05 + 5.0 * ud(rng);
    if (kind == 3) {
      p.lb[i] -= 100.0;
      p.ub[i] += 100.0;
      p.x_star[i] = -1.0 + 2.0 * ud(rng);
    } else if (kind == 2) {
      if (r < 0.5) {
        p.x_star[i] = p.lb[i];
        y[i] = -mult;
      } else {
        p.x_star[i] = p.ub[i];
        y[i] = mult;
      }
    } else if (kind == 1) {
      if (r < 0.2) {  // coinciding bounds, multiplier of either sign
        p.ub[i] = p.lb[i];
        p.x_star[i] = p.lb[i];
        y[i] = (ud(rng) - 0.5) * mult;
      } else if (r < 0.45) {  // active with zero multiplier (weakly active)
        p.x_star[i] = ud(rng) < 0.5 ? p.lb[i] : p.ub[i];
      } else if (r < 0.7) {
        p.x_star[i] = p.ub[i];
        y[i] = mult;
      } else {
        p.x_star[i] = p.lb[i] + (p.ub[i] - p.lb[i]) * ud(rng);
      }
    } else {
      if (r < 0.3) {
        p.x_star[i] = p.lb[i];
        y[i] = -mult;
      } else if (r < 0.6) {
        p.x_star[i] = p.ub[i];
        y[i] = mult;
      } else {
        p.x_star[i] = p.lb[i] + (p.ub[i] - p.lb[i]) * (0.05 + 0.9 * ud(rng));
      }
    }
  }
  p.g = -p.h * p.x_star - y;
  p.has_star = true;
  return p;
}

// Independent KKT certificate: returns the worst violation, scaled.
double kkt_violation(const Problem& p, const VectorXd& x, const VectorXd& y) {
  const int n = static_cast<int>(x.size());
  const double scale = 1.0 + p.g.cwiseAbs().maxCoeff() + p.h.cwiseAbs().maxCoeff();
  double worst = 0.0;
  const VectorXd stat = p.h * x + p.g + y;  // stationarity
  worst = std::max(worst, stat.cwiseAbs().maxCoeff() / scale);
  for (int i = 0; i < n; ++i) {
    // primal feasibility
    worst = std::max(worst, std::max(p.lb[i] - x[i], x[i] - p.ub[i]));
    if (p.lb[i] == p.ub[i]) continue;
    const double yl = std::max(0.0, -y[i]);
    const double yu = std::max(0.0, y[i]);
    // dual feasibility (sign) and complementarity: a lower multiplier needs x at lb, an upper at ub
    worst = std::max(worst, yl * std::abs(x[i] - p.lb[i]) / scale);
    worst = std::max(worst, yu * std::abs(p.ub[i] - x[i]) / scale);
  }
  return worst;
}

BoxQpSolver make_solver(const Problem& p, int max_iter = 500) {
  BoxQpSettings s;
  s.max_iterations = max_iter;
  BoxQpSolver solver(static_cast<int>(p.g.size()), s);
  EXPECT_TRUE(solver.set_hessian(p.h));
  return solver;
}

class RandomBoxQp : public ::testing::TestWithParam<int> {};

TEST_P(RandomBoxQp, KktCertificateHoldsOnHundredsOfProblems) {
  const int kind = GetParam();
  std::mt19937 rng(1234 + kind);
  std::uniform_int_distribution<int> nd(1, 60);
  int solved = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const int n = trial < 10 ? 60 : nd(rng);
    const Problem p = make_problem(rng, n, kind);
    BoxQpSolver solver = make_solver(p);
    const QpStatus st = solver.solve(p.g, p.lb, p.ub, false);
    ASSERT_EQ(st, QpStatus::kOptimal) << "trial " << trial << " n " << n;
    const double v = kkt_violation(p, solver.solution(), solver.multipliers());
    EXPECT_LT(v, 1e-8) << "trial " << trial << " n " << n;
    EXPECT_LT(solver.info().kkt_residual, 1e-6 * (1.0 + p.g.cwiseAbs().maxCoeff()));
    // The optimum is unique (H positive definite): compare with the constructed one.
    const double tol = kind == 1 ? 1e-5 : 1e-7;
    EXPECT_LT((solver.solution() - p.x_star).cwiseAbs().maxCoeff(), tol) << "trial " << trial;
    ++solved;
  }
  EXPECT_EQ(solved, 150);
}

std::string kind_name(const ::testing::TestParamInfo<int>& info) {
  switch (info.param) {
    case 0:
      return "generic";
    case 1:
      return "degenerate";
    case 2:
      return "saturated";
    default:
      return "unconstrained";
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, RandomBoxQp, ::testing::Values(0, 1, 2, 3), kind_name);

// Brute force for small n: try every assignment free/lower/upper, keep the KKT point.
VectorXd brute_force(const Problem& p) {
  const int n = static_cast<int>(p.g.size());
  int total = 1;
  for (int i = 0; i < n; ++i) total *= 3;
  double best = std::numeric_limits<double>::infinity();
  VectorXd best_x = VectorXd::Zero(n);
  for (int code = 0; code < total; ++code) {
    std::vector<int> s(n);
    int c = code;
    for (int i = 0; i < n; ++i) {
      s[i] = c % 3;
      c /= 3;
    }
    VectorXd x = VectorXd::Zero(n);
    std::vector<int> free_idx;
    for (int i = 0; i < n; ++i) {
      if (s[i] == 1)
        x[i] = p.lb[i];
      else if (s[i] == 2)
        x[i] = p.ub[i];
      else
        free_idx.push_back(i);
    }
    const int f = static_cast<int>(free_idx.size());
    if (f > 0) {
      MatrixXd hff(f, f);
      VectorXd rhs(f);
      for (int a = 0; a < f; ++a) {
        rhs[a] = -p.g[free_idx[a]];
        for (int i = 0; i < n; ++i)
          if (s[i] != 0) rhs[a] -= p.h(free_idx[a], i) * x[i];
        for (int b = 0; b < f; ++b) hff(a, b) = p.h(free_idx[a], free_idx[b]);
      }
      const VectorXd xf = hff.llt().solve(rhs);
      for (int a = 0; a < f; ++a) x[free_idx[a]] = xf[a];
    }
    bool feasible = true;
    for (int i = 0; i < n; ++i)
      feasible = feasible && x[i] >= p.lb[i] - 1e-12 && x[i] <= p.ub[i] + 1e-12;
    if (!feasible) continue;
    const double cost = 0.5 * x.dot(p.h * x) + p.g.dot(x);
    if (cost < best) {
      best = cost;
      best_x = x;
    }
  }
  return best_x;
}

TEST(BoxQp, MatchesBruteForceOnSmallProblems) {
  std::mt19937 rng(99);
  std::normal_distribution<double> nd(0.0, 3.0);
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 1 + trial % 6;
    Problem p;
    p.h = random_spd(rng, n, 2.0);
    p.g.resize(n);
    p.lb.resize(n);
    p.ub.resize(n);
    for (int i = 0; i < n; ++i) {
      p.g[i] = nd(rng) * 10.0;
      p.lb[i] = -std::abs(nd(rng));
      p.ub[i] = std::abs(nd(rng));
    }
    BoxQpSolver solver = make_solver(p);
    ASSERT_EQ(solver.solve(p.g, p.lb, p.ub, false), QpStatus::kOptimal);
    const VectorXd ref = brute_force(p);
    EXPECT_LT((solver.solution() - ref).cwiseAbs().maxCoeff(), 1e-8) << "trial " << trial;
    EXPECT_LT(kkt_violation(p, solver.solution(), solver.multipliers()), 1e-9);
  }
}

TEST(BoxQp, InfiniteBoundsAreUnconstrained) {
  std::mt19937 rng(5);
  Problem p = make_problem(rng, 30, 3);
  p.lb.setConstant(-std::numeric_limits<double>::infinity());
  p.ub.setConstant(std::numeric_limits<double>::infinity());
  BoxQpSolver solver = make_solver(p);
  ASSERT_EQ(solver.solve(p.g, p.lb, p.ub, false), QpStatus::kOptimal);
  EXPECT_LT((solver.solution() - p.x_star).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(solver.info().active_bounds, 0);
  EXPECT_EQ(solver.multipliers().cwiseAbs().maxCoeff(), 0.0);
}

TEST(BoxQp, WarmStartGivesTheColdAnswer) {
  std::mt19937 rng(77);
  std::normal_distribution<double> nd(0.0, 1.0);
  const int n = 60;
  Problem p = make_problem(rng, n, 0);
  BoxQpSolver warm = make_solver(p);
  BoxQpSolver cold = make_solver(p);
  ASSERT_EQ(warm.solve(p.g, p.lb, p.ub, false), QpStatus::kOptimal);
  int warm_changes = 0;
  int cold_changes = 0;
  for (int trial = 0; trial < 200; ++trial) {
    // A drifting gradient, like successive MPC ticks; sometimes shifted by a block.
    for (int i = 0; i < n; ++i) p.g[i] += 0.3 * nd(rng);
    if (trial % 10 == 5) warm.shift_warm_start(3, 1);
    ASSERT_EQ(warm.solve(p.g, p.lb, p.ub, true), QpStatus::kOptimal);
    ASSERT_EQ(cold.solve(p.g, p.lb, p.ub, false), QpStatus::kOptimal);
    EXPECT_LT((warm.solution() - cold.solution()).cwiseAbs().maxCoeff(), 1e-9) << trial;
    EXPECT_LT(kkt_violation(p, warm.solution(), warm.multipliers()), 1e-9);
    warm_changes += warm.info().working_set_changes;
    cold_changes += cold.info().working_set_changes;
  }
  // Warm starting must save work, which is its only point.
  EXPECT_LT(warm_changes, cold_changes);
}

TEST(BoxQp, WarmStartFromAWrongWorkingSetRecovers) {
  std::mt19937 rng(8);
  Problem a = make_problem(rng, 40, 2);  // everything at a bound
  Problem b = a;
  b.g = -a.g;  // opposite bounds are optimal now
  BoxQpSolver solver = make_solver(a);
  ASSERT_EQ(solver.solve(a.g, a.lb, a.ub, false), QpStatus::kOptimal);
  ASSERT_EQ(solver.solve(b.g, b.lb, b.ub, true), QpStatus::kOptimal);
  EXPECT_LT(kkt_violation(b, solver.solution(), solver.multipliers()), 1e-9);
}

TEST(BoxQp, IterationCapReturnsIterationLimitWithAFeasibleIterate) {
  std::mt19937 rng(3);
  bool found = false;
  for (int trial = 0; trial < 200 && !found; ++trial) {
    Problem p = make_problem(rng, 60, 0);
    BoxQpSolver full = make_solver(p);
    ASSERT_EQ(full.solve(p.g, p.lb, p.ub, false), QpStatus::kOptimal);
    if (full.info().iterations < 4) continue;
    found = true;
    BoxQpSolver capped = make_solver(p, 2);
    EXPECT_EQ(capped.solve(p.g, p.lb, p.ub, false), QpStatus::kIterationLimit);
    EXPECT_EQ(capped.info().iterations, 2);
    const VectorXd& x = capped.solution();
    EXPECT_TRUE(((x - p.lb).array() >= 0.0).all() && ((p.ub - x).array() >= 0.0).all());
    // Zero iterations: the projection of the first subproblem, still feasible.
    BoxQpSolver zero = make_solver(p, 0);
    EXPECT_EQ(zero.solve(p.g, p.lb, p.ub, false), QpStatus::kIterationLimit);
    EXPECT_TRUE(((zero.solution() - p.lb).array() >= 0.0).all());
    EXPECT_TRUE(((p.ub - zero.solution()).array() >= 0.0).all());
  }
  EXPECT_TRUE(found) << "no random problem needed 4 or more iterations";
}

TEST(BoxQp, InfeasibleBoundsAreReported) {
  std::mt19937 rng(4);
  Problem p = make_problem(rng, 10, 0);
  p.lb[3] = p.ub[3] + 1e-6;
  BoxQpSolver solver = make_solver(p);
  EXPECT_EQ(solver.solve(p.g, p.lb, p.ub, false), QpStatus::kInfeasible);
  EXPECT_EQ(solver.info().status, QpStatus::kInfeasible);
  p.lb[3] = std::numeric_limits<double>::infinity();
  p.ub[3] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(solver.solve(p.g, p.lb, p.ub, false), QpStatus::kInfeasible);
}

TEST(BoxQp, BadDataIsANumericalFailure) {
  std::mt19937 rng(6);
  Problem p = make_problem(rng, 10, 0);
  BoxQpSolver solver = make_solver(p);
  VectorXd g = p.g;
  g[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.solve(g, p.lb, p.ub, false), QpStatus::kNumericalFailure);
  MatrixXd indefinite = p.h;
  indefinite(0, 0) = -1.0;
  EXPECT_FALSE(solver.set_hessian(indefinite));
  EXPECT_FALSE(solver.has_hessian());
  EXPECT_EQ(solver.solve(p.g, p.lb, p.ub, false), QpStatus::kNumericalFailure);
  // Re-setting a good Hessian (as the nonlinear MPC does every tick) recovers.
  EXPECT_TRUE(solver.set_hessian(p.h));
  EXPECT_EQ(solver.solve(p.g, p.lb, p.ub, false), QpStatus::kOptimal);
}

TEST(BoxQp, ResettingTheHessianSolvesTheNewProblem) {
  std::mt19937 rng(10);
  BoxQpSolver solver(25);
  for (int trial = 0; trial < 20; ++trial) {
    const Problem p = make_problem(rng, 25, trial % 3);
    ASSERT_TRUE(solver.set_hessian(p.h));
    ASSERT_EQ(solver.solve(p.g, p.lb, p.ub, true), QpStatus::kOptimal);
    EXPECT_LT(kkt_violation(p, solver.solution(), solver.multipliers()), 1e-8);
  }
}

TEST(BoxQp, ShiftMovesTheWorkingSetByBlocks) {
  Problem p;
  p.h = MatrixXd::Identity(6, 6);
  p.g.resize(6);
  p.g << 5, -5, 0, 5, 0, -5;  // optimum -g clamped to [-1, 1]
  p.lb = VectorXd::Constant(6, -1.0);
  p.ub = VectorXd::Constant(6, 1.0);
  BoxQpSolver solver = make_solver(p);
  ASSERT_EQ(solver.solve(p.g, p.lb, p.ub, false), QpStatus::kOptimal);
  const auto before = solver.working_set();
  EXPECT_EQ(before[0], BoundState::kLower);
  EXPECT_EQ(before[1], BoundState::kUpper);
  EXPECT_EQ(before[2], BoundState::kFree);
  solver.shift_warm_start(3, 1);
  const auto& after = solver.working_set();
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(after[i], before[3 + i]);
    EXPECT_EQ(after[3 + i], before[3 + i]);  // last block repeated
  }
}

TEST(BoxQp, SettingsAreValidated) {
  BoxQpSettings s;
  s.max_iterations = -1;
  EXPECT_THROW(s.validate(), ConfigError);
  s = BoxQpSettings{};
  s.tolerance = 0.0;
  EXPECT_THROW(s.validate(), ConfigError);
  try {
    BoxQpSettings bad;
    bad.tolerance = -2.0;
    bad.validate("qp");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("tolerance"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("-2"), std::string::npos);
  }
  EXPECT_THROW(BoxQpSolver(0), ConfigError);
  EXPECT_STREQ(to_string(QpStatus::kIterationLimit), "iteration_limit");
  EXPECT_STREQ(to_string(QpStatus::kOptimal), "optimal");
  EXPECT_STREQ(to_string(QpStatus::kInfeasible), "infeasible");
  EXPECT_STREQ(to_string(QpStatus::kNumericalFailure), "numerical_failure");
}

}  // namespace
}  // namespace mavmpc
