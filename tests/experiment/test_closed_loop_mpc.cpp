// The model-predictive controllers in closed loop on the full simulator: the paper's
// experiments fly, limits hold, the disturbance observer makes tracking offset free.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mavmpc/control/lmpc.hpp"
#include "mavmpc/experiment/closed_loop.hpp"
#include "mavmpc/experiment/controller_factory.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "support/command_checks.hpp"
#include "support/scenario_text.hpp"

namespace mavmpc {
namespace {

const std::string kScenarios = std::string(MAVMPC_SOURCE_DIR) + "/config/scenarios/";

using test::neo_scenario;

using test::fly;

using test::expect_commands_within_limits;

// Steady-state position error over the last seconds of a run [m].
double steady_error(const RunResult& r, double last_s) {
  Vec3 mean = Vec3::Zero();
  int n = 0;
  const double t_end = r.ticks.back().time_s;
  for (const TickRecord& t : r.ticks) {
    if (t.time_s < t_end - last_s) continue;
    mean += t.truth.position_m - t.reference.position_m;
    ++n;
  }
  return (mean / n).norm();
}

class ClosedLoopMpc : public ::testing::TestWithParam<const char*> {};

TEST_P(ClosedLoopMpc, StepInXSettlesWithoutOffsetWithConstraintsActive) {
  const Scenario s = load_scenario_file(kScenarios + "step_x.yaml");
  const RunResult r = fly(GetParam(), s);
  ASSERT_FALSE(r.summary.crashed) << r.summary.crash_reason;
  ASSERT_TRUE(r.summary.step.has_value());
  EXPECT_TRUE(r.summary.step->settled);
  EXPECT_LT(r.summary.step->overshoot_pct, 5.0);
  EXPECT_GT(r.summary.step->rise_time_s, 0.8);  // paper: about 1.6 s for the linear MPC
  EXPECT_LT(r.summary.step->rise_time_s, 2.2);
  EXPECT_LT(steady_error(r, 2.0), 0.005);
  EXPECT_GT(r.summary.saturation_fraction, 0.0);  // the 2 m step drives inputs to their bounds
  EXPECT_EQ(r.summary.solver_failures, 0);
  expect_commands_within_limits(r, s.vehicle);
  // The step uses the thrust range up to its limit (the paper's Fig. 6 for the NMPC).
  double thrust_max = 0.0;
  for (const TickRecord& t : r.ticks) thrust_max = std::max(thrust_max, t.command.thrust_n);
  EXPECT_GT(thrust_max, 0.97 * s.vehicle.limits.thrust_max_n);
}

TEST_P(ClosedLoopMpc, HoversAndTracksTheAggressiveTrajectoryInWind) {
  const Scenario hover = load_scenario_file(kScenarios + "hover_no_wind.yaml");
  const RunResult h = fly(GetParam(), hover);
  ASSERT_FALSE(h.summary.crashed) << h.summary.crash_reason;
  EXPECT_LT(h.summary.rmse.xyz, 0.01);
  expect_commands_within_limits(h, hover.vehicle);

  const Scenario agg = load_scenario_file(kScenarios + "aggressive_wind.yaml");
  const RunResult a = fly(GetParam(), agg);
  ASSERT_FALSE(a.summary.crashed) << a.summary.crash_reason;
  EXPECT_LT(a.summary.rmse.xyz, 0.10);  // paper: 10.8 cm on the real vehicle
  EXPECT_EQ(a.summary.solver_failures, 0);
  expect_commands_within_limits(a, agg.vehicle);
}

TEST_P(ClosedLoopMpc, HorizonAndStepAreRunTimeSettings) {
  for (const char* settings :
       {"{horizon_steps: 10, dt_s: 0.15}", "{horizon_steps: 40, dt_s: 0.05}"}) {
    const Scenario s = neo_scenario(std::string("duration_s: 8\nreference_preview: false\n") +
                                    "trajectory: {type: step, position_m: [0, 0, 1], "
                                    "amplitude_m: [1, 0, 0], step_time_s: 1}\n" +
                                    "controller: {lmpc: " + settings + "}\n");
    auto c = make_controller(GetParam(), s);
    EXPECT_EQ(c->horizon_steps(), s.lmpc.horizon_steps);  // the NMPC takes the LMPC's horizon
    EXPECT_EQ(c->horizon_dt_s(), s.lmpc.dt_s);
    const RunResult r = run_closed_loop(s, *c);
    ASSERT_FALSE(r.summary.crashed) << settings;
    EXPECT_LT(steady_error(r, 1.0), 0.01) << settings;
    expect_commands_within_limits(r, s.vehicle);
  }
}

// With the observer the steady-state error in a constant 11 m/s wind is below 5 mm;
// without it the MPC, which has no integrator of its own, keeps a visible offset.
TEST_P(ClosedLoopMpc, ObserverMakesTrackingInConstantWindOffsetFree) {
  const std::string body = R"(duration_s: 15
trajectory: {type: hover, position_m: [0, 0, 1]}
wind: {mean_mps: [11, 0, 0]}
)";
  const RunResult on = fly(GetParam(), neo_scenario(body));
  ASSERT_FALSE(on.summary.crashed);
  EXPECT_LT(steady_error(on, 3.0), 0.005);
  const RunResult off = fly(GetParam(), neo_scenario(body + "observer: {enabled: false}\n"));
  ASSERT_FALSE(off.summary.crashed);
  EXPECT_GT(steady_error(off, 3.0), 0.05);
}

// Ticks on which the pitch command reverses a large move of the previous tick: the signature
// of a real-time iteration flipping between the ends of the box.
int pitch_chatter_ticks(const RunResult& r) {
  int count = 0;
  for (std::size_t i = 2; i < r.ticks.size(); ++i) {
    const double d1 = r.ticks[i - 1].command.pitch_rad - r.ticks[i - 2].command.pitch_rad;
    const double d2 = r.ticks[i].command.pitch_rad - r.ticks[i - 1].command.pitch_rad;
    if (d1 * d2 < 0 && std::abs(d1) > 0.2 && std::abs(d2) > 0.2) ++count;
  }
  return count;
}

// Paper §7.4 where the physics lets it show: on the 8 m step the vehicle starts at the tilt
// and thrust limits. With identical weights the NMPC, whose model knows that tilt at T_max
// costs height, rises faster and keeps its altitude; the LMPC's decoupled model (eq. 8-9)
// loses a quarter of a metre of height (measured: rise 1.73 vs 1.77 s, 6 vs 26 cm).
TEST(ClosedLoopMpcModels, LargeStepShowsTheNonlinearModel) {
  const Scenario s = load_scenario_file(kScenarios + "step_x_large.yaml");
  const RunResult l = fly("lmpc", s);
  const RunResult n = fly("nmpc", s);
  for (const RunResult* r : {&l, &n}) {
    ASSERT_FALSE(r->summary.crashed) << r->controller << ": " << r->summary.crash_reason;
    ASSERT_TRUE(r->summary.step.has_value());
    EXPECT_TRUE(r->summary.step->settled) << r->controller;
    EXPECT_EQ(r->summary.reference_limited_ticks, 0);  // the governor is off
    expect_commands_within_limits(*r, s.vehicle);
  }
  EXPECT_LT(n.summary.step->rise_time_s, 0.99 * l.summary.step->rise_time_s);
  EXPECT_LT(n.summary.max_altitude_error_m, 0.1);
  EXPECT_GT(l.summary.max_altitude_error_m, 0.15);
}

// On that step the vehicle starts at the tilt and thrust limits. With the plain Gauss-Newton
// Hessian, full steps made the roll and pitch commands flip between the ends of the box and the
// vehicle fell out of the sky; the trust region (trust_region_angle_rad) held it. The tilt
// curvature of the Hessian (src/control/nmpc.cpp) removes the cause: the real-time
// iteration is now stable on the step even with full steps, and with the trust region as well.
TEST(ClosedLoopMpcModels, TiltCurvatureKeepsTheRealTimeIterationStableOnTheLargeStep) {
  const Scenario trusted = load_scenario_file(kScenarios + "step_x_large.yaml");
  Scenario full_steps = trusted;
  full_steps.nmpc.trust_region_angle_rad = 3.0;
  for (const Scenario* s : {static_cast<const Scenario*>(&full_steps), &trusted}) {
    const RunResult r = fly("nmpc", *s);
    ASSERT_FALSE(r.summary.crashed) << r.summary.crash_reason;
    EXPECT_EQ(pitch_chatter_ticks(r), 0) << s->nmpc.trust_region_angle_rad;
    EXPECT_LT(r.summary.max_altitude_error_m, 0.1) << s->nmpc.trust_region_angle_rad;
  }
}

// Without the reference governor, an unannounced 20 m jump: the NMPC (model and trust region)
// trades speed for height and arrives; the LMPC's decoupled thrust flies it into the ground,
// which is why the governor sits in front of every controller.
TEST(ClosedLoopMpcModels, TwentyMetreJumpWithoutTheGovernor) {
  Scenario s =
      load_scenario_file(std::string(MAVMPC_SOURCE_DIR) + "/config/faults/reference_jump_20m.yaml");
  s.reference_governor.enabled = false;
  const RunResult n = fly("nmpc", s);
  ASSERT_FALSE(n.summary.crashed) << n.summary.crash_reason;
  EXPECT_LT(n.summary.max_altitude_error_m, 0.8);  // of the 2 m hover height
  EXPECT_LT(std::abs(n.ticks.back().truth.position_m.x() - 20.0), 0.05);
  expect_commands_within_limits(n, s.vehicle);
  const RunResult l = fly("lmpc", s);
  EXPECT_TRUE(l.summary.crashed);
}

INSTANTIATE_TEST_SUITE_P(BothMpcs, ClosedLoopMpc, ::testing::Values("lmpc", "nmpc"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace mavmpc
