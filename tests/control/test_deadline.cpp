// The optional per-tick time budget: deterministic with a budget of 0 (the first, mandatory step
// runs, nothing after it) and with one far too large to matter. No timed assertions.
#include <gtest/gtest.h>

#include <chrono>

#include "mavmpc/control/lmpc.hpp"
#include "mavmpc/control/nmpc.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/qp/box_qp.hpp"
#include "test_lmpc_util.hpp"

namespace mavmpc {
namespace {

// A 10 m step from rest: many bounds become active, so a cold QP needs several iterations.
ControllerInput step_input(const ReferenceHorizon* ref) {
  ControllerInput in;
  in.state.position_m = Vec3(0, 0, 2);
  in.reference = ref;
  return in;
}

TEST(Deadline, BoxQpStopsAtAPastDeadlineWithAFeasiblePoint) {
  const int n = 6;
  Eigen::MatrixXd h = Eigen::MatrixXd::Identity(n, n) * 2.0;
  h(0, 1) = h(1, 0) = 0.5;
  Eigen::VectorXd g = Eigen::VectorXd::LinSpaced(n, -10.0, 10.0);
  Eigen::VectorXd lb = Eigen::VectorXd::Constant(n, -1.0), ub = Eigen::VectorXd::Constant(n, 1.0);
  BoxQpSolver qp(n);
  ASSERT_TRUE(qp.set_hessian(h));
  ASSERT_EQ(qp.solve(g, lb, ub, false), QpStatus::kOptimal);
  const Eigen::VectorXd optimal = qp.solution();
  EXPECT_FALSE(qp.info().deadline_reached);

  qp.set_deadline(std::chrono::steady_clock::now() - std::chrono::seconds(1));
  const QpStatus s = qp.solve(g, lb, ub, false);
  EXPECT_EQ(s, QpStatus::kIterationLimit);
  EXPECT_TRUE(qp.info().deadline_reached);
  EXPECT_TRUE((qp.solution().array() >= lb.array()).all());
  EXPECT_TRUE((qp.solution().array() <= ub.array()).all());

  qp.clear_deadline();
  EXPECT_EQ(qp.solve(g, lb, ub, false), QpStatus::kOptimal);
  EXPECT_FALSE(qp.info().deadline_reached);
  EXPECT_LT((qp.solution() - optimal).norm(), 1e-12);
}

TEST(Deadline, LinearMpcWithAZeroBudgetReportsItAndStaysInLimits) {
  const VehicleParams v = lmpc_test::test_vehicle();
  LinearMpcSettings s;
  LinearMpc unlimited(v, s);
  s.deadline_us = 0.0;
  LinearMpc limited(v, s);
  const ReferenceHorizon ref = lmpc_test::constant_reference(20, 0.1, Vec3(10, 0, 2));
  const ControllerOutput a = unlimited.update(step_input(&ref));
  const ControllerOutput b = limited.update(step_input(&ref));
  EXPECT_EQ(a.status, ControllerStatus::kOk);
  EXPECT_GT(a.info.iterations, 0);  // the step needs iterations, so the budget must cut them
  EXPECT_EQ(b.status, ControllerStatus::kDeadline);
  EXPECT_EQ(b.info.iterations, 0);
  EXPECT_TRUE(limited.qp().info().deadline_reached);
  EXPECT_TRUE(within_limits(b.command, v.limits));
}

TEST(Deadline, LinearMpcWithAGenerousBudgetIsUnchanged) {
  const VehicleParams v = lmpc_test::test_vehicle();
  LinearMpcSettings s;
  LinearMpc unlimited(v, s);
  s.deadline_us = 1e6;  // a second per tick
  LinearMpc limited(v, s);
  const ReferenceHorizon ref = lmpc_test::constant_reference(20, 0.1, Vec3(10, 0, 2));
  const ControllerOutput a = unlimited.update(step_input(&ref));
  const ControllerOutput b = limited.update(step_input(&ref));
  EXPECT_EQ(b.status, ControllerStatus::kOk);
  EXPECT_EQ(a.command.pitch_rad, b.command.pitch_rad);
  EXPECT_EQ(a.command.thrust_n, b.command.thrust_n);
}

TEST(Deadline, NonlinearMpcStopsAfterTheFirstSqpIteration) {
  const VehicleParams v = lmpc_test::test_vehicle();
  NonlinearMpcSettings s;
  s.sqp_iterations = 5;
  NonlinearMpc unlimited(v, s);
  s.deadline_us = 0.0;
  NonlinearMpc limited(v, s);
  const ReferenceHorizon ref = lmpc_test::constant_reference(20, 0.1, Vec3(10, 0, 2));
  const ControllerOutput a = unlimited.update(step_input(&ref));
  const ControllerOutput b = limited.update(step_input(&ref));
  EXPECT_EQ(unlimited.last_sqp_iterations(), 5);
  EXPECT_NE(a.status, ControllerStatus::kDeadline);
  EXPECT_EQ(limited.last_sqp_iterations(), 1);
  EXPECT_EQ(b.status, ControllerStatus::kDeadline);
  EXPECT_TRUE(within_limits(b.command, v.limits));
  // The next tick starts from that iterate and is still inside the limits.
  ControllerInput next = step_input(&ref);
  next.state.time_s = 0.01;
  const ControllerOutput c = limited.update(next);
  EXPECT_EQ(c.status, ControllerStatus::kDeadline);
  EXPECT_TRUE(within_limits(c.command, v.limits));
}

TEST(Deadline, RealTimeIterationCutsItsQp) {
  const VehicleParams v = lmpc_test::test_vehicle();
  NonlinearMpcSettings s;  // one SQP iteration per tick: only the QP can be cut
  NonlinearMpc unlimited(v, s);
  s.deadline_us = 0.0;
  NonlinearMpc limited(v, s);
  const ReferenceHorizon ref = lmpc_test::constant_reference(20, 0.1, Vec3(10, 0, 2));
  const ControllerOutput a = unlimited.update(step_input(&ref));
  const ControllerOutput b = limited.update(step_input(&ref));
  EXPECT_GT(a.info.iterations, 0);
  EXPECT_EQ(a.status, ControllerStatus::kOk);
  EXPECT_EQ(b.status, ControllerStatus::kDeadline);
  EXPECT_TRUE(within_limits(b.command, v.limits));
}

TEST(Deadline, SettingsRejectOutOfRangeBudgets) {
  LinearMpcSettings l;
  l.deadline_us = -1.0;
  EXPECT_THROW(l.validate(), ConfigError);
  l.deadline_us = 2e6;
  EXPECT_THROW(l.validate(), ConfigError);
  NonlinearMpcSettings n;
  n.deadline_us = -1.0;
  EXPECT_THROW(n.validate(), ConfigError);
  EXPECT_EQ(nonlinear_mpc_settings_from(LinearMpcSettings{}).deadline_us, std::nullopt);
  LinearMpcSettings with;
  with.deadline_us = 250.0;
  EXPECT_EQ(nonlinear_mpc_settings_from(with).deadline_us, 250.0);
}

}  // namespace
}  // namespace mavmpc
