// No heap allocation after construction: the box-QP solve, set_hessian and LinearMpc::update
// are run inside a counting scope (tests/support/allocation_counter).

#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

#include "mavmpc/control/lmpc.hpp"
#include "mavmpc/qp/box_qp.hpp"
#include "support/allocation_counter.hpp"
#include "support/qp_failure_injection.hpp"

namespace mavmpc {
namespace {

using test::AllocationScope;

TEST(NoAllocation, CounterSeesAllocations) {
  // The check must be able to fail: both std::vector and Eigen allocations are counted.
  long n_vec = 0;
  long n_eigen = 0;
  {
    AllocationScope scope;
    std::vector<int> v(100);
    v[3] = 1;
    n_vec = scope.count();
  }
  {
    AllocationScope scope;
    Eigen::VectorXd e = Eigen::VectorXd::Zero(1000);
    e[5] = 1.0;
    n_eigen = scope.count();
  }
  EXPECT_GE(n_vec, 1);
  EXPECT_GE(n_eigen, 1);
}

TEST(NoAllocation, BoxQpSolveAndSetHessian) {
  const int n = 60;
  std::mt19937 rng(1);
  std::normal_distribution<double> nd(0.0, 1.0);
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m(i, j) = nd(rng);
  const Eigen::MatrixXd h = m * m.transpose() + Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd g(n);
  for (int i = 0; i < n; ++i) g[i] = 20.0 * nd(rng);
  const Eigen::VectorXd lb = Eigen::VectorXd::Constant(n, -1.0);
  const Eigen::VectorXd ub = Eigen::VectorXd::Constant(n, 1.0);
  BoxQpSolver solver(n);
  long count = 0;
  QpStatus cold = QpStatus::kNumericalFailure, warm = cold;
  bool ok = false;
  {
    AllocationScope scope;
    ok = solver.set_hessian(h);
    cold = solver.solve(g, lb, ub, false);
    solver.shift_warm_start(3, 2);
    warm = solver.solve(g, lb, ub, true);
    count = scope.count();
  }
  EXPECT_TRUE(ok);
  EXPECT_EQ(cold, QpStatus::kOptimal);
  EXPECT_EQ(warm, QpStatus::kOptimal);
  EXPECT_GT(solver.info().active_bounds, 0);
  EXPECT_EQ(count, 0);
}

ReferenceHorizon reference_at(const Vec3& p) {
  ReferenceHorizon r(20, 0.1);
  for (auto& pt : r.points) pt.position_m = p;
  return r;
}

TEST(NoAllocation, LinearMpcUpdate) {
  const VehicleParams v = neo_hexacopter();
  LinearMpcSettings s;
  s.r_delta_command = Vec3(0.3, 0.3, 0.01);
  LinearMpc c(v, s);
  const ReferenceHorizon at_rest = reference_at(Vec3::Zero());
  const ReferenceHorizon far = reference_at(Vec3(10.0, -3.0, 2.0));
  ReferenceHorizon bad = far;
  bad.points[4].velocity_mps.x() = std::numeric_limits<double>::quiet_NaN();
  ControllerInput in;
  in.external_force_n = Vec3(1.0, 2.0, -1.0);
  std::vector<ControllerStatus> statuses;
  statuses.reserve(64);
  long count = 0;
  {
    AllocationScope scope;
    for (int i = 0; i < 30; ++i) {
      in.state.time_s = 0.01 * i;
      in.reference = i < 10 ? &at_rest : &far;
      statuses.push_back(c.update(in).status);
    }
    c.reset();
    statuses.push_back(c.update(in).status);  // cold after reset
    in.reference = &bad;
    statuses.push_back(c.update(in).status);  // invalid reference
    in.state.position_m.x() = std::numeric_limits<double>::quiet_NaN();
    statuses.push_back(c.update(in).status);  // invalid state
    in.state.position_m.x() = 0.0;
    in.reference = &far;
    mavmpc::QpFailureInjection::set(c, true);
    statuses.push_back(c.update(in).status);  // LQR fallback
    mavmpc::QpFailureInjection::set(c, false);
    count = scope.count();
  }
  EXPECT_EQ(count, 0);
  ASSERT_EQ(statuses.size(), 34u);
  for (int i = 0; i < 31; ++i) EXPECT_EQ(statuses[i], ControllerStatus::kOk) << i;
  EXPECT_EQ(statuses[31], ControllerStatus::kInvalidInput);
  EXPECT_EQ(statuses[32], ControllerStatus::kInvalidInput);
  EXPECT_EQ(statuses[33], ControllerStatus::kSolverFailed);
}

}  // namespace
}  // namespace mavmpc
