// The two QP paths of both MPCs (condensed dense active set, stage-wise Riccati active set) run
// side by side in closed loop on the same states, at N = 20 and at N = 80 over the same 2 s
// horizon: their plans and commands must agree tick by tick (the QP has a unique solution, so
// any difference is a solver error), with and without the rate weight, through saturated
// manoeuvres. The Riccati path is also checked against the no-allocation contract.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "mavmpc/control/lmpc.hpp"
#include "mavmpc/control/nmpc.hpp"
#include "mavmpc/sim/attitude_loop_plant.hpp"
#include "mavmpc/trajectory/circle_trajectory.hpp"
#include "nmpc_test_util.hpp"
#include "support/allocation_counter.hpp"

namespace mavmpc {
namespace {

struct PathCase {
  int horizon;
  bool rate;
};

std::string case_name(const ::testing::TestParamInfo<PathCase>& info) {
  return "N" + std::to_string(info.param.horizon) + (info.param.rate ? "_rate" : "");
}

// A 3 m step with a tilted, moving start, then a circle: pitch, roll and thrust saturate.
template <class Mpc, class Settings>
void run_side_by_side(const Settings& base, double tol) {
  const VehicleParams v = nmpc_test::test_vehicle();
  Settings sc = base, sr = base;
  sc.qp_method = QpMethod::kCondensed;
  sr.qp_method = QpMethod::kRiccati;
  Mpc cond(v, sc);
  Mpc ric(v, sr);
  ASSERT_EQ(cond.qp_method(), QpMethod::kCondensed);
  ASSERT_EQ(ric.qp_method(), QpMethod::kRiccati);
  AttitudeLoopPlant plant(v);
  VehicleState s0 = plant.state();
  s0.position_m = Vec3(-3.0, 2.0, -1.0);
  s0.velocity_mps = Vec3(1.0, -1.0, 0.5);
  plant.reset(s0);
  CircleSettings cs;
  cs.radius_m = 2.0;
  cs.speed_mps = 3.0;
  cs.ramp_time_s = 1.0;
  const CircleTrajectory circle(cs);
  ReferenceHorizon ref(base.horizon_steps, base.dt_s);
  ControllerInput in;
  in.reference = &ref;
  in.external_force_n = Vec3(1.0, -0.5, 0.3);
  int saturated = 0;
  double worst = 0.0;
  for (int i = 0; i < 250; ++i) {
    in.state = plant.state();
    circle.sample_horizon(in.state.time_s, ref);
    const ControllerOutput a = cond.update(in);
    const ControllerOutput b = ric.update(in);
    ASSERT_EQ(a.status, ControllerStatus::kOk) << i;
    ASSERT_EQ(b.status, ControllerStatus::kOk) << i;
    EXPECT_EQ(a.saturated, b.saturated) << i;
    saturated += a.saturated;
    const double d = std::max({std::abs(a.command.roll_rad - b.command.roll_rad),
                               std::abs(a.command.pitch_rad - b.command.pitch_rad),
                               std::abs(a.command.thrust_n - b.command.thrust_n) / v.mass_kg});
    worst = std::max(worst, d);
    EXPECT_LT(d, tol) << "tick " << i;
    EXPECT_LT(b.info.kkt_residual, 1e-7) << i;
    plant.set_command(a.command);
    plant.advance(0.01);
  }
  EXPECT_GE(saturated, 10);  // the bounds are exercised
  ::testing::Test::RecordProperty("max_command_difference", std::to_string(worst));
}

class QpPaths : public ::testing::TestWithParam<PathCase> {};

TEST_P(QpPaths, LinearMpcPathsAgree) {
  LinearMpcSettings s;
  s.horizon_steps = GetParam().horizon;
  s.dt_s = 2.0 / s.horizon_steps;
  if (GetParam().rate) s.r_delta_command = Vec3(2.0, 2.0, 0.05);
  run_side_by_side<LinearMpc>(s, 1e-9);
}

TEST_P(QpPaths, NonlinearMpcRtiPathsAgree) {
  // Both paths carry the tilt curvature of the Hessian: the condensed one in H, the
  // Riccati one in its stage state Hessians.
  NonlinearMpcSettings s;
  s.horizon_steps = GetParam().horizon;
  s.dt_s = 2.0 / s.horizon_steps;
  if (GetParam().rate) s.r_delta_command = Vec3(2.0, 2.0, 0.05);
  // The RTI feeds each QP solution into the next linearisation, so rounding differences of the
  // two factorisations propagate from tick to tick; they stay at rounding level.
  run_side_by_side<NonlinearMpc>(s, 1e-8);
}

INSTANTIATE_TEST_SUITE_P(HorizonsAndRate, QpPaths,
                         ::testing::Values(PathCase{20, false}, PathCase{20, true},
                                           PathCase{80, false}, PathCase{80, true}),
                         case_name);

TEST(QpPaths, AutoPicksByHorizon) {
  const VehicleParams v = nmpc_test::test_vehicle();
  NonlinearMpcSettings s;
  // The NMPC's Riccati path is the faster one at every measured N: auto takes it at N = 20 too.
  EXPECT_EQ(NonlinearMpc(v, s).qp_method(), QpMethod::kRiccati);
  s.horizon_steps = std::max(kNmpcRiccatiFrom, 5);  // a short horizon too (dt at most 1 s)
  s.dt_s = 2.0 / s.horizon_steps;
  EXPECT_EQ(NonlinearMpc(v, s).qp_method(), QpMethod::kRiccati);
  s.qp_method = QpMethod::kCondensed;
  EXPECT_EQ(NonlinearMpc(v, s).qp_method(), QpMethod::kCondensed);
  LinearMpcSettings l;
  EXPECT_EQ(LinearMpc(v, l).qp_method(), QpMethod::kCondensed);
  l.horizon_steps = kLmpcRiccatiFrom;
  l.dt_s = 2.0 / l.horizon_steps;
  EXPECT_EQ(LinearMpc(v, l).qp_method(), QpMethod::kRiccati);
}

TEST(QpPaths, RiccatiPathsAllocateNothing) {
  const VehicleParams v = nmpc_test::test_vehicle();
  NonlinearMpcSettings s;
  s.horizon_steps = 80;
  s.dt_s = 0.025;
  s.qp_method = QpMethod::kRiccati;
  s.r_delta_command = Vec3(0.2, 0.2, 0.01);
  NonlinearMpc n(v, s);
  LinearMpcSettings l;
  l.horizon_steps = 80;
  l.dt_s = 0.025;
  l.qp_method = QpMethod::kRiccati;
  LinearMpc lin(v, l);
  AttitudeLoopPlant plant(v);
  ReferenceHorizon ref = nmpc_test::hover_reference(80, 0.025, Vec3(3.0, -2.0, 1.0));
  ControllerInput in;
  in.reference = &ref;
  std::vector<ControllerStatus> st;
  st.reserve(200);
  long count = 0;
  {
    test::AllocationScope scope;
    for (int i = 0; i < 60; ++i) {
      in.state = plant.state();
      const ControllerOutput out = n.update(in);
      st.push_back(out.status);
      st.push_back(lin.update(in).status);
      plant.set_command(out.command);
      plant.advance(0.01);
    }
    count = scope.count();
  }
  EXPECT_EQ(count, 0);
  for (std::size_t i = 0; i < st.size(); ++i) EXPECT_EQ(st[i], ControllerStatus::kOk) << i;
}

}  // namespace
}  // namespace mavmpc
