// No heap allocation in NonlinearMpc::prepare(), feedback() or update() after construction.
// Counted by tests/support/allocation_counter (operator new and Eigen's allocator both end in
// the interposed malloc family).

#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <limits>
#include <new>
#include <vector>

#include "mavmpc/control/nmpc.hpp"
#include "mavmpc/sim/attitude_loop_plant.hpp"
#include "mavmpc/trajectory/circle_trajectory.hpp"
#include "nmpc_test_util.hpp"
#include "support/allocation_counter.hpp"
#include "support/qp_failure_injection.hpp"

namespace mavmpc {
namespace {

using test::AllocationScope;

TEST(NmpcNoAllocation, CounterSeesAllocations) {
  long n_new = 0, n_eigen = 0;
  {
    AllocationScope scope;
    auto* p = new std::vector<int>(100);
    (*p)[3] = 1;
    delete p;
    n_new = scope.count();
  }
  {
    AllocationScope scope;
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(50, 50);
    m(1, 1) = 1.0;
    n_eigen = scope.count();
  }
  EXPECT_GE(n_new, 2);
  EXPECT_GE(n_eigen, 1);
}

void run_without_allocation(IntegratorType type, int sqp_iterations) {
  const VehicleParams v = nmpc_test::test_vehicle();
  NonlinearMpcSettings s;
  s.integrator = type;
  s.sqp_iterations = sqp_iterations;
  s.r_delta_command = Vec3(0.2, 0.2, 0.01);
  NonlinearMpc c(v, s);
  AttitudeLoopPlant plant(v);
  CircleSettings cs;
  cs.radius_m = 2.0;
  cs.speed_mps = 3.0;
  cs.ramp_time_s = 1.0;
  const CircleTrajectory circle(cs);
  ReferenceHorizon ref(s.horizon_steps, s.dt_s);
  ReferenceHorizon bad(s.horizon_steps, s.dt_s);
  ControllerInput in;
  in.reference = &ref;
  in.external_force_n = Vec3(1.0, -0.5, 0.3);
  std::vector<ControllerStatus> statuses;
  statuses.reserve(400);
  long count = 0;
  {
    AllocationScope scope;
    for (int i = 0; i < 300; ++i) {
      in.state = plant.state();
      circle.sample_horizon(in.state.time_s, ref);
      const ControllerOutput out = c.update(in);
      statuses.push_back(out.status);
      plant.set_command(out.command);
      plant.advance(0.01);
    }
    c.prepare(0.01);
    statuses.push_back(c.feedback(in).status);
    c.reset();
    statuses.push_back(c.update(in).status);  // cold start after reset
    bad = ref;
    bad.points[3].position_m.x() = std::numeric_limits<double>::quiet_NaN();
    in.reference = &bad;
    statuses.push_back(c.update(in).status);  // invalid input
    in.reference = &ref;
    mavmpc::QpFailureInjection::set(c, true);
    statuses.push_back(c.update(in).status);  // solver failure fallback
    mavmpc::QpFailureInjection::set(c, false);
    statuses.push_back(c.update(in).status);
    count = scope.count();
  }
  EXPECT_EQ(count, 0);
  const std::size_t n = statuses.size();
  ASSERT_EQ(n, 305u);
  for (std::size_t i = 0; i < 302; ++i) EXPECT_EQ(statuses[i], ControllerStatus::kOk) << i;
  EXPECT_EQ(statuses[302], ControllerStatus::kInvalidInput);
  EXPECT_EQ(statuses[303], ControllerStatus::kSolverFailed);
  EXPECT_EQ(statuses[304], ControllerStatus::kOk);
}

TEST(NmpcNoAllocation, RtiWithRk4) { run_without_allocation(IntegratorType::kRk4, 1); }
TEST(NmpcNoAllocation, SqpWithGaussLegendre) {
  run_without_allocation(IntegratorType::kGaussLegendre4, 3);
}

}  // namespace
}  // namespace mavmpc
