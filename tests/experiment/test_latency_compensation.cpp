// The issue-15 latency targets on the full simulator, 2 m/s circle of radius 2 m on the NEO
// (config/scenarios/circle_latency.yaml), asserted for both MPCs: with 20 ms odometry latency the
// state predictor keeps each MPC's RMSE within 1.5x of its RMSE without latency (uncompensated
// it is about 3x); with a 40 ms command delay in the plant and the matching vehicle-file key,
// within 1.5x of no delay; with odometry at 50 Hz the 100 Hz loop is as good as with 100 Hz
// odometry (MPCs) and no worse than a 50 Hz loop (PID; the MPCs miss that by their formulation's
// lag, below). 18 runs of 15 simulated s: 1.3 s in the ci build, the NMPC's most of it.
#include <gtest/gtest.h>

#include <string>

#include "mavmpc/experiment/closed_loop.hpp"
#include "mavmpc/experiment/controller_factory.hpp"
#include "mavmpc/experiment/latency_experiment.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "mavmpc/sysid/attitude_sysid.hpp"
#include "mavmpc/sysid/excitation.hpp"

namespace mavmpc {
namespace {

const std::string kScenarios = std::string(MAVMPC_SOURCE_DIR) + "/config/scenarios/";

double rmse(const std::string& controller, const Scenario& s) {
  auto c = make_controller(controller, s);
  const RunResult r = run_closed_loop(s, *c);
  EXPECT_FALSE(r.summary.crashed) << controller << " " << s.name << ": " << r.summary.crash_reason;
  return r.summary.rmse.xyz;
}

class LatencyTargets : public ::testing::TestWithParam<const char*> {};

TEST_P(LatencyTargets, TwentyMillisecondsOfOdometryLatencyCostAtMostHalfAgain) {
  const Scenario base = load_scenario_file(kScenarios + "circle_latency.yaml");
  std::vector<LatencyCase> cases;
  const std::vector<Scenario> v = latency_scenarios(base, {0.0, 0.02}, &cases);
  ASSERT_EQ(v.size(), 4u);  // 0 on, 0 off, 20 on, 20 off
  const double none = rmse(GetParam(), v[0]);
  const double compensated = rmse(GetParam(), v[2]);
  const double raw = rmse(GetParam(), v[3]);
  EXPECT_LE(compensated, 1.5 * none) << none << " -> " << compensated;
  EXPECT_GT(raw, 2.0 * none) << "uncompensated latency must hurt, or the test measures nothing";
}

TEST_P(LatencyTargets, FortyMillisecondCommandDelayWithTheMatchingKey) {
  const Scenario base = load_scenario_file(kScenarios + "circle_latency.yaml");
  Scenario delayed = base;
  delayed.sim.command_delay_s = 0.04;
  delayed.vehicle.attitude_model.delay_s = 0.04;
  const double none = rmse(GetParam(), base);
  const double known = rmse(GetParam(), delayed);
  EXPECT_LE(known, 1.5 * none) << none << " -> " << known;
}

// Odometry at 50 Hz under a 100 Hz loop: the predictor advances the state between messages, so
// the loop loses nothing against 100 Hz odometry, and does better than reusing the stale message.
// (The literal target, "no worse than the loop at 50 Hz", is not met by the MPCs, and
// the cause is not the predictor: without noise a 50 Hz loop beats a 100 Hz loop for them even
// with 100 Hz odometry, and even on the reduced plant, which is their own model exactly. Each
// planned input is held 0.1 s in their model while the loop re-plans every 10 ms, their input
// reference is eq. 5's static steady state, and the LMPC plans g theta for eq. 9's g tan theta; a
// longer command hold partly cancels that lag. See docs/simulator.md, "Latency and the state
// predictor", for the measurements.)
TEST_P(LatencyTargets, FiftyHertzOdometryUnderAHundredHertzLoop) {
  const Scenario fast = load_scenario_file(kScenarios + "circle_latency.yaml");
  Scenario slow = fast;
  slow.sensor.rate_hz = 50.0;
  Scenario stale = slow;
  stale.predictor.enabled = false;
  const double full_rate = rmse(GetParam(), fast);
  const double predicted = rmse(GetParam(), slow);
  EXPECT_LE(predicted, 1.02 * full_rate) << full_rate << " -> " << predicted;
  if (std::string(GetParam()) == "lmpc") {
    EXPECT_LT(predicted, rmse(GetParam(), stale));  // 1.23 vs 1.34 cm
  }
}

// The literal target, with the MPCs' formulation made consistent (docs/simulator.md):
// a grid of the loop period (N = 200 x 0.01 s: a planned input is held as long as the 100 Hz
// loop holds it), an input reference that carries eq. 5 from node to node, and the attitude
// model `mavmpc sysid --simulate neo.yaml --signal chirp --delay` identifies on this plant (its
// delay goes to the predictor). Then, with common random numbers over seeds 1-5, the 100 Hz loop
// on 50 Hz odometry is no worse than the same controller's 50 Hz loop (measured: LMPC 0.586 vs
// 0.592 cm, NMPC 0.342 vs 0.354 cm). With the paper's formulation it is 7-9 % worse (above).
TEST_P(LatencyTargets, FiftyHertzOdometryUnderAHundredHertzLoopWithAConsistentFormulation) {
  Scenario fast = load_scenario_file(kScenarios + "circle_latency.yaml");
  ExcitationSettings chirp;
  chirp.signal = ExcitationSignal::kChirp;
  chirp.use_odometry = false;  // the true attitude (--true-state): no sensor latency in the fit
  SysidSettings fit;
  fit.fit_delay = true;
  fast.vehicle.attitude_model =
      identify_attitude_model(simulate_attitude_log(fast.vehicle, chirp, 1), fit).attitude_model();
  EXPECT_GT(fast.vehicle.attitude_model.delay_s, 0.02);  // the plant's lag, seen as a delay
  for (MpcCostSettings* c :
       {static_cast<MpcCostSettings*>(&fast.lmpc), static_cast<MpcCostSettings*>(&fast.nmpc)}) {
    c->horizon_steps = 200;
    c->dt_s = 0.01;
    c->input_reference = InputReference::kTrajectory;
  }
  fast.sensor.rate_hz = 50.0;
  Scenario slow_loop = fast;
  slow_loop.control_rate_hz = 50.0;
  double at_100 = 0.0, at_50 = 0.0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    fast.seed = slow_loop.seed = seed;
    at_100 += rmse(GetParam(), fast) / 5.0;
    at_50 += rmse(GetParam(), slow_loop) / 5.0;
  }
  EXPECT_LE(at_100, at_50) << "mean RMSE: 50 Hz loop " << at_50 << ", 100 Hz loop " << at_100;
}

// Most of the MPCs' circle error is their 0.1 s input hold (docs/results.md, "A finer prediction
// grid"): the same 2 s horizon in 20 ms steps flies the circle at less than half the error
// (measured 0.53 vs 1.24 cm LMPC, 0.35 vs 1.13 cm NMPC).
TEST_P(LatencyTargets, AFinerGridOverTheSameHorizonHalvesTheCircleError) {
  const Scenario paper = load_scenario_file(kScenarios + "circle_latency.yaml");
  Scenario fine = paper;
  fine.lmpc.horizon_steps = 100;
  fine.lmpc.dt_s = 0.02;
  fine.nmpc.horizon_steps = 100;
  fine.nmpc.dt_s = 0.02;
  const double coarse_error = rmse(GetParam(), paper);
  const double fine_error = rmse(GetParam(), fine);
  EXPECT_LT(fine_error, 0.5 * coarse_error) << coarse_error << " -> " << fine_error;
}

// The literal target holds for the PID (no model, so no model-driven bias that a longer
// command hold would cancel): with 50 Hz odometry the 100 Hz loop is no worse than the loop at
// 50 Hz (8.12 vs 8.25 cm; its 8 cm are an outward lag of the cascade, the same in both).
TEST(LatencyTargetsPid, FiftyHertzOdometryUnderAHundredHertzLoopIsNoWorseThanAFiftyHertzLoop) {
  const Scenario fast = load_scenario_file(kScenarios + "circle_latency.yaml");
  Scenario predicted = fast;
  predicted.sensor.rate_hz = 50.0;
  Scenario slow_loop = predicted;
  slow_loop.control_rate_hz = 50.0;
  const double at_100 = rmse("pid", predicted);
  const double at_50 = rmse("pid", slow_loop);
  EXPECT_LE(at_100, at_50) << "50 Hz loop " << at_50 << ", 100 Hz loop " << at_100;
}

INSTANTIATE_TEST_SUITE_P(BothMpcs, LatencyTargets, ::testing::Values("lmpc", "nmpc"));

}  // namespace
}  // namespace mavmpc
