// The closed-loop runner on the full simulator with the PID baseline: it flies the paper's
// experiments with bounded error, never sends an out-of-limit command, reports crashes instead
// of hanging, is deterministic by seed, and writes every documented results key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "mavmpc/control/pid_controller.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/experiment/closed_loop.hpp"
#include "mavmpc/experiment/controller_factory.hpp"
#include "mavmpc/experiment/results_io.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "support/command_checks.hpp"
#include "support/scenario_text.hpp"

namespace mavmpc {
namespace {

const std::string kScenarios = std::string(MAVMPC_SOURCE_DIR) + "/config/scenarios/";

using test::neo_scenario;

RunResult run_pid(const Scenario& s) {
  PidController pid(s.vehicle, s.pid);
  return run_closed_loop(s, pid);
}

using test::expect_commands_within_limits;

TEST(ClosedLoopPid, HoversWithoutWindToMillimetres) {
  const Scenario s = load_scenario_file(kScenarios + "hover_no_wind.yaml");
  const RunResult r = run_pid(s);
  EXPECT_FALSE(r.summary.crashed) << r.summary.crash_reason;
  EXPECT_EQ(r.ticks.size(), 3000u);  // 30 s at 100 Hz
  EXPECT_LT(r.summary.rmse.xyz, 0.01);
  EXPECT_GT(r.summary.rmse.xyz, 0.0);  // sensor noise moves it: not a frozen plant
  expect_commands_within_limits(r, s.vehicle);
}

TEST(ClosedLoopPid, HoversInElevenMetrePerSecondWind) {
  const Scenario s = load_scenario_file(kScenarios + "hover_wind.yaml");
  const RunResult r = run_pid(s);
  EXPECT_FALSE(r.summary.crashed) << r.summary.crash_reason;
  EXPECT_LT(r.summary.rmse.xyz, 0.06);
  // The wind pushes along +x: the vehicle must lean into it (negative pitch) on average.
  double pitch = 0.0;
  for (std::size_t i = r.ticks.size() / 2; i < r.ticks.size(); ++i) {
    pitch += euler_from_quaternion(r.ticks[i].truth.attitude).pitch_rad;
  }
  pitch /= static_cast<double>(r.ticks.size() - r.ticks.size() / 2);
  EXPECT_LT(pitch, -0.03);
  expect_commands_within_limits(r, s.vehicle);
}

TEST(ClosedLoopPid, StepInXRisesAndSettlesWithoutOffset) {
  const Scenario s = load_scenario_file(kScenarios + "step_x.yaml");
  const RunResult r = run_pid(s);
  EXPECT_FALSE(r.summary.crashed) << r.summary.crash_reason;
  ASSERT_TRUE(r.summary.step.has_value());
  const StepMetrics& m = *r.summary.step;
  EXPECT_TRUE(m.rose);
  EXPECT_TRUE(m.settled);
  EXPECT_GT(m.rise_time_s, 0.3);  // a 3.4 kg hexacopter cannot jump
  EXPECT_LT(m.rise_time_s, 2.0);
  EXPECT_LT(m.overshoot_pct, 10.0);
  EXPECT_LT(m.settling_time_s, 5.0);
  const Vec3 final_error = r.ticks.back().truth.position_m - r.ticks.back().reference.position_m;
  EXPECT_LT(final_error.norm(), 0.02);
  expect_commands_within_limits(r, s.vehicle);
}

TEST(ClosedLoopPid, TracksACircle) {
  const Scenario s = neo_scenario(R"(duration_s: 20
trajectory: {type: circle, center_m: [0, 0, 1], radius_m: 2, speed_mps: 2, ramp_time_s: 2}
metrics: {start_s: 5}
)");
  const RunResult r = run_pid(s);
  EXPECT_FALSE(r.summary.crashed) << r.summary.crash_reason;
  EXPECT_LT(r.summary.rmse.xyz, 0.10);
  EXPECT_LT(r.summary.max_error_m, 0.25);
  EXPECT_GT(r.summary.reference_peak_speed_mps, 1.9);
  expect_commands_within_limits(r, s.vehicle);
}

TEST(ClosedLoopPid, FliesTheAggressiveTrajectoryInWind) {
  const Scenario s = load_scenario_file(kScenarios + "aggressive_wind.yaml");
  const RunResult r = run_pid(s);
  EXPECT_FALSE(r.summary.crashed) << r.summary.crash_reason;
  EXPECT_LT(r.summary.rmse.xyz, 0.30);
  expect_commands_within_limits(r, s.vehicle);
}

// A controller that always commands full pitch: the vehicle leaves the safety box and the
// run is reported as crashed instead of running on (or hanging).
class RunawayController : public Controller {
 public:
  std::string name() const override { return "runaway"; }
  int horizon_steps() const override { return 0; }
  double horizon_dt_s() const override { return 0.1; }
  ControllerOutput update(const ControllerInput&) noexcept override {
    ControllerOutput o;
    o.command.pitch_rad = 0.7;
    o.command.thrust_n = 38.0;
    return o;
  }
  void reset() noexcept override {}
};

// A controller that returns NaN: the runner stops and names it.
class NanController : public RunawayController {
 public:
  ControllerOutput update(const ControllerInput& in) noexcept override {
    ControllerOutput o = RunawayController::update(in);
    if (in.state.time_s > 1.0) o.command.thrust_n = std::nan("");
    return o;
  }
};

TEST(ClosedLoop, LeavingTheSafetyBoxIsReportedAsACrash) {
  const Scenario s = neo_scenario(R"(duration_s: 60
trajectory: {type: hover, position_m: [0, 0, 1]}
safety: {max_position_error_m: 5}
)");
  RunawayController c;
  const RunResult r = run_closed_loop(s, c);
  EXPECT_TRUE(r.summary.crashed);
  EXPECT_THAT(r.summary.crash_reason, ::testing::HasSubstr("safety box"));
  EXPECT_LT(r.summary.duration_s, 10.0);  // stopped when it happened
  EXPECT_GT(r.summary.duration_s, 0.5);
}

TEST(ClosedLoop, ANonFiniteCommandIsReportedAndNeverSent) {
  const Scenario s =
      neo_scenario("duration_s: 5\ntrajectory: {type: hover, position_m: [0, 0, 1]}\n");
  NanController c;
  const RunResult r = run_closed_loop(s, c);
  EXPECT_TRUE(r.summary.crashed);
  EXPECT_THAT(r.summary.crash_reason, ::testing::HasSubstr("non-finite"));
}

TEST(ClosedLoop, SameSeedGivesBitIdenticalRunsAndAnotherSeedDoesNot) {
  Scenario s = load_scenario_file(kScenarios + "hover_wind.yaml");
  s.duration_s = 5.0;
  s.metrics_start_s = 0.0;
  const RunResult a = run_pid(s);
  const RunResult b = run_pid(s);
  ASSERT_EQ(a.ticks.size(), b.ticks.size());
  for (std::size_t i = 0; i < a.ticks.size(); ++i) {
    ASSERT_EQ(a.ticks[i].truth.position_m, b.ticks[i].truth.position_m) << i;
    ASSERT_EQ(a.ticks[i].estimate.velocity_mps, b.ticks[i].estimate.velocity_mps) << i;
    ASSERT_EQ(a.ticks[i].command.thrust_n, b.ticks[i].command.thrust_n) << i;
  }
  s.seed = 2;
  const RunResult c = run_pid(s);
  EXPECT_NE(a.ticks.back().truth.position_m, c.ticks.back().truth.position_m);
}

TEST(ResultsIo, ResultsJsonHasEveryDocumentedKey) {
  Scenario s = load_scenario_file(kScenarios + "step_x.yaml");
  s.duration_s = 4.0;
  const RunResult r = run_pid(s);
  const nlohmann::json j = nlohmann::json::parse(results_json(r));
  for (const char* k :
       {"controller", "scenario", "rmse_m", "max_error_m", "max_altitude_error_m", "step",
        "solve_time_us", "saturation_fraction", "solver_failures", "crashed", "duration_s"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  double largest_z_error = 0.0;
  for (const TickRecord& t : r.ticks) {
    largest_z_error =
        std::max(largest_z_error, std::abs(t.truth.position_m.z() - t.reference.position_m.z()));
  }
  EXPECT_NEAR(j["max_altitude_error_m"].get<double>(), largest_z_error, 1e-12);  // window: all
  for (const char* k : {"x", "y", "z", "xyz"}) EXPECT_TRUE(j["rmse_m"][k].is_number()) << k;
  for (const char* k : {"rise_time_s", "overshoot_pct", "settling_time_s"}) {
    EXPECT_TRUE(j["step"].contains(k)) << k;
  }
  for (const char* k : {"mean", "p50", "p99", "max"}) {
    EXPECT_TRUE(j["solve_time_us"][k].is_number()) << k;
  }
  EXPECT_EQ(j["controller"], "pid");
  EXPECT_EQ(j["scenario"], "step_x");
  EXPECT_EQ(j["crashed"], false);
  EXPECT_NEAR(j["duration_s"].get<double>(), 4.0, 1e-9);
  EXPECT_NEAR(j["rmse_m"]["xyz"].get<double>(), r.summary.rmse.xyz, 1e-12);
  // `run` ticks evenly: the time-weighted RMSE is the per-tick one to rounding, so figures that
  // compare runs do not depend on which is read.
  for (const char* k : {"x", "y", "z", "xyz"}) {
    const double per_tick = j["rmse_m"][k].get<double>();
    ASSERT_TRUE(j["rmse_time_weighted_m"][k].is_number()) << k;
    EXPECT_GT(per_tick, 0.0) << k;
    EXPECT_NEAR(j["rmse_time_weighted_m"][k].get<double>(), per_tick, 1e-9 * per_tick) << k;
  }

  // A hover run has no step figures: null, not made-up numbers.
  Scenario h = load_scenario_file(kScenarios + "hover_no_wind.yaml");
  h.duration_s = 1.0;
  h.metrics_start_s = 0.0;
  EXPECT_TRUE(nlohmann::json::parse(results_json(run_pid(h)))["step"].is_null());
}

TEST(ResultsIo, LogCsvHasAHeaderAndOneRowPerTick) {
  Scenario s = load_scenario_file(kScenarios + "hover_no_wind.yaml");
  s.duration_s = 2.0;
  s.metrics_start_s = 0.0;
  const RunResult r = run_pid(s);
  std::ostringstream out;
  write_log_csv(out, r);
  std::istringstream in(out.str());
  std::string header, line;
  std::getline(in, header);
  EXPECT_THAT(header, ::testing::StartsWith("time_s,x_m,y_m,z_m"));
  for (const char* col : {"est_x_m", "ref_x_m", "cmd_thrust_n", "status", "solve_time_us"}) {
    EXPECT_THAT(header, ::testing::HasSubstr(col));
  }
  const auto columns = std::count(header.begin(), header.end(), ',');
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), columns);
  }
  EXPECT_EQ(rows, static_cast<int>(r.ticks.size()));
  EXPECT_EQ(rows, 200);
}

TEST(ControllerFactory, UnknownNameListsTheAllowedOnes) {
  const Scenario s = load_scenario_file(kScenarios + "hover_no_wind.yaml");
  EXPECT_EQ(make_controller("pid", s)->name(), "pid");
  try {
    make_controller("mpc", s);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("'mpc'"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("pid"));
  }
}

}  // namespace
}  // namespace mavmpc
