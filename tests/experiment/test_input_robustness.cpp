// Strict YAML (duplicate keys, complete "allowed here" lists), error texts that name
// the file and the key, logs that are never cut, the run's events and failures reported.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "mavmpc/control/pid_controller.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/experiment/closed_loop.hpp"
#include "mavmpc/experiment/controller_factory.hpp"
#include "mavmpc/experiment/results_io.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "mavmpc/model/vehicle_params.hpp"
#include "support/scenario_text.hpp"

namespace mavmpc {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

const std::string kVehicles = std::string(MAVMPC_SOURCE_DIR) + "/config/vehicles/";

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

using test::neo_scenario;

std::string scenario_error(const std::string& body) {
  try {
    neo_scenario(body);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for:\n" << body;
  return "";
}

const char* kHover = "trajectory: {type: hover, position_m: [0, 0, 1]}\n";

// --- 5. duplicate keys -------------------------------------------------------------------------

TEST(StrictYaml, DuplicateScenarioKeyIsRefusedWithBothLines) {
  const std::string e = scenario_error(std::string(kHover) + "duration_s: 3\nduration_s: 5\n");
  EXPECT_THAT(e, AllOf(HasSubstr("test.yaml:4: duplicate key 'duration_s'"),
                       HasSubstr("already given on line 3")));
}

TEST(StrictYaml, DuplicateKeyInANestedSectionIsRefused) {
  const std::string e = scenario_error(std::string(kHover) +
                                       "duration_s: 3\nsafety:\n  max_tilt_deg: 60\n"
                                       "  max_tilt_deg: 70\n");
  EXPECT_THAT(e, HasSubstr("test.yaml:6: duplicate key 'safety.max_tilt_deg'"));
}

TEST(StrictYaml, DuplicateVehicleKeyIsRefusedWithBothLines) {
  std::string text = file_text(kVehicles + "neo.yaml");
  text.replace(text.find("mass_kg: 3.42"), 13, "mass_kg: 3.42\nmass_kg: 9.0");
  try {
    parse_vehicle_yaml(text, "heavy.yaml");
    FAIL() << "accepted two mass_kg";
  } catch (const ConfigError& e) {
    EXPECT_THAT(std::string(e.what()), AllOf(HasSubstr("heavy.yaml:6: duplicate key 'mass_kg'"),
                                             HasSubstr("already given on line 5")));
  }
}

// --- 6. the allowed list names every key the section accepts -----------------------------------

TEST(StrictYaml, UnknownControllerSectionListsEveryControllerKey) {
  const std::string e = scenario_error(std::string(kHover) + "duration_s: 3\n" +
                                       "controller:\n  lmcp: {horizon_steps: 10}\n");
  EXPECT_THAT(e, AllOf(HasSubstr("unknown key 'controller.lmcp'"), HasSubstr("lmpc"),
                       HasSubstr("nmpc"), HasSubstr("pid"), HasSubstr("deadline_us"),
                       HasSubstr("reference_governor"), HasSubstr("stale_state_timeout_s")));
}

TEST(StrictYaml, UnknownTopLevelKeyListsEverySection) {
  const std::string e = scenario_error(std::string(kHover) + "duration_s: 3\nsimulaton: {}\n");
  EXPECT_THAT(e, HasSubstr("unknown key 'simulaton'"));
  for (const char* key : {"simulation", "wind", "sensor", "safety", "observer", "faults",
                          "controller", "metrics", "disturbance", "seed", "control_rate_hz"}) {
    EXPECT_THAT(e, HasSubstr(key)) << key;
  }
}

// --- 7. a duration shorter than one control tick -----------------------------------------------

TEST(StrictYaml, DurationShorterThanOneControlTickIsRefused) {
  EXPECT_THAT(
      scenario_error(std::string(kHover) + "duration_s: 0.001\n"),
      HasSubstr("'duration_s' = 0.001: must be at least one control tick (0.01 s at 100 Hz)"));
}

// --- 4. every physical quantity has a range a real vehicle could have ---------------------------

TEST(PhysicalRanges, HugeValuesAreRefusedStatingTheWholeRange) {
  const std::string base = std::string(kHover) + "duration_s: 3\n";
  EXPECT_THAT(scenario_error(base + "sensor: {position_noise_m: 1e299}\n"),
              HasSubstr("'sensor.position_noise_m' = 1e+299: must be in [0, 10]"));
  EXPECT_THAT(scenario_error(base + "wind: {mean_mps: [1e300, 0, 0]}\n"),
              HasSubstr("must be in [-100, 100]"));
  EXPECT_THAT(scenario_error(base + "wind: {turbulence_intensity_mps: 1e6}\n"),
              HasSubstr("must be in [0, 50]"));
  EXPECT_THAT(scenario_error(base + "disturbance: {force_n: [0, 0, 1e300]}\n"),
              HasSubstr("must be in [-100000, 100000]"));
  EXPECT_THAT(scenario_error(base + "observer: {max_force_n: 1e300}\n"),
              HasSubstr("must be in (0, 100000]"));
  const std::string neo = file_text(kVehicles + "neo.yaml");
  auto vehicle_error = [&neo](const std::string& from, const std::string& to) {
    std::string text = neo;
    text.replace(text.find(from), from.size(), to);
    try {
      parse_vehicle_yaml(text, "v.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(vehicle_error("[0.0609, 0.0688, 0.129]", "[1e300, 1e300, 1e300]"),
              HasSubstr("must be in [-1000, 1000]"));
  EXPECT_THAT(vehicle_error("thrust_constant: 1.269e-5", "thrust_constant: 1e300"),
              HasSubstr("'thrust_constant' = 1e+300: must be in (0, 1]"));
  EXPECT_THAT(vehicle_error("mass_kg: 3.42", "mass_kg: 1e300"),
              HasSubstr("'mass_kg' = 1e+300: must be in (0, 1000]"));
  EXPECT_THAT(vehicle_error("motor_time_constant_s: 0.0182", "motor_time_constant_s: 1e200"),
              HasSubstr("must be in (0, 10]"));
}

// --- 8. errors that point the right way --------------------------------------------------------

TEST(ErrorTexts, InfeasibleModelMassNamesTheScenarioAndTheFaultKey) {
  // NEO: hover 33.55 N, T_max 40.3 N: a model 30 % heavier cannot hover.
  const std::string e =
      scenario_error(std::string(kHover) + "duration_s: 3\nfaults:\n  model: {mass_scale: 1.3}\n");
  EXPECT_THAT(e, AllOf(HasSubstr("test.yaml:5: 'faults.model.mass_scale' = 1.3"),
                       HasSubstr("outside its thrust range (13.5, 40.3) N"),
                       HasSubstr("must be in (0.5, 1.20")));
  EXPECT_THAT(e, Not(HasSubstr("lmpc vehicle")));
  EXPECT_NO_THROW(
      neo_scenario(std::string(kHover) + "duration_s: 3\nfaults:\n  model: {mass_scale: 1.19}\n"));
}

TEST(ErrorTexts, AllocationRankErrorNamesTheFile) {
  VehicleParams v = load_vehicle_file(kVehicles + "neo.yaml");
  for (RotorSpec& r : v.rotors) r.position_m = Vec3::Zero();  // no lever arms: no torques
  try {
    v.validate("flat.yaml");
    FAIL() << "a vehicle without torque authority validated";
  } catch (const ConfigError& e) {
    EXPECT_THAT(std::string(e.what()),
                AllOf(HasSubstr("flat.yaml: "), HasSubstr("allocation matrix rank")));
  }
}

// --- 3. the log is never cut -------------------------------------------------------------------

std::size_t columns(const std::string& line) {
  return static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
}

TEST(LogCsv, EveryRowHasTheHeadersColumnsWithExtremeFiniteValues) {
  RunResult run;
  run.controller = "pid";
  run.scenario = "extreme";
  for (double big : {1e299, -1.7e308, 1e-300}) {
    TickRecord t;
    t.time_s = big;
    t.truth.position_m = Vec3(big, -big, big);
    t.truth.velocity_mps = Vec3(big, big, -big);
    t.estimate = t.truth;
    t.reference.position_m = Vec3(big, big, big);
    t.reference.velocity_mps = Vec3(-big, big, big);
    t.reference.acceleration_mps2 = Vec3(big, -big, big);
    t.reference.yaw_rad = big;
    t.command = AttitudeCommand{big, big, big, big};
    t.external_force_est_n = Vec3(big, big, big);
    t.external_force_true_n = Vec3(big, big, big);
    t.wind_mps = Vec3(-big, -big, -big);
    t.info.solve_time_us = big;
    run.ticks.push_back(t);
  }
  std::ostringstream out;
  write_log_csv(out, run);
  std::istringstream in(out.str());
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(columns(header), 47u);
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(columns(line), columns(header)) << "row " << rows << " cut: " << line.size();
    EXPECT_EQ(line.substr(line.size() - 4), ",0,1");  // the last columns are there
  }
  EXPECT_EQ(rows, 3);
}

// --- 10, 11, 13. what a run reports ------------------------------------------------------------

RunResult run_pid(const Scenario& s, const std::atomic<bool>* stop = nullptr) {
  PidController pid(s.vehicle, s.pid);
  return run_closed_loop(s, pid, stop);
}

TEST(RunReport, SubMillimetreDipBelowTheGroundPrintsTheValueThatCrossed) {
  // Hover on the ground line: sensor noise makes the vehicle dip a fraction of a millimetre. No
  // ground plane (it would hold the vehicle up): the safety floor alone judges the dip.
  const Scenario s = neo_scenario(
      "trajectory: {type: hover, position_m: [0, 0, 0]}\nduration_s: 5\n"
      "safety: {min_altitude_m: 0}\nsimulation: {ground: {enabled: false}}\n");
  const RunResult r = run_pid(s);
  ASSERT_TRUE(r.summary.crashed);
  const std::string& reason = r.summary.crash_reason;
  const std::size_t at = reason.find("z = ");
  ASSERT_NE(at, std::string::npos) << reason;
  const double z = std::strtod(reason.c_str() + at + 4, nullptr);
  EXPECT_LT(z, 0.0) << reason;  // "-0.00" would read as 0: not below the bound
  EXPECT_GT(z, -0.01) << reason;
  EXPECT_THAT(reason, HasSubstr("safety.min_altitude_m = 0 m"));
}

TEST(RunReport, SinkingBeyondTheAltitudeLossBoundIsAFailureWithItsReason) {
  // A downward force beyond what the thrust margin can hold: the vehicle sinks (through where a
  // ground would be: without one, the altitude-loss bound is what stops the run).
  const Scenario s = neo_scenario(std::string(kHover) +
                                  "duration_s: 10\ndisturbance: {force_n: [0, 0, -15]}\n"
                                  "safety: {max_altitude_loss_m: 1.0}\n"
                                  "simulation: {ground: {enabled: false}}\n");
  const RunResult r = run_pid(s);
  ASSERT_TRUE(r.summary.crashed);
  EXPECT_THAT(r.summary.crash_reason,
              AllOf(HasSubstr("lost altitude"), HasSubstr("below the lowest reference height 1"),
                    HasSubstr("safety.max_altitude_loss_m = 1 m")));
  const double z_end = r.ticks.back().truth.position_m.z();
  EXPECT_LT(z_end, 0.05);  // it stopped soon after sinking 1 m below z = 1
}

TEST(RunReport, AStopRequestEndsTheRunIncompleteWithItsReason) {
  const Scenario s = neo_scenario(std::string(kHover) + "duration_s: 3\n");
  const std::atomic<bool> stop{true};
  const RunResult r = run_pid(s, &stop);
  EXPECT_FALSE(r.summary.complete);
  EXPECT_THAT(r.summary.stop_reason, HasSubstr("stopped by request at t = 0.00 s"));
  EXPECT_TRUE(r.ticks.empty());
  EXPECT_THAT(results_json(r), HasSubstr("\"complete\": false"));
  const RunResult full = run_pid(s);
  EXPECT_TRUE(full.summary.complete);
  EXPECT_EQ(full.ticks.size(), 300u);
}

TEST(RunReport, ReferenceLimitingIsInTheSummaryAndMeansCouldNotFollow) {
  const Scenario s = load_scenario_file(std::string(MAVMPC_SOURCE_DIR) +
                                        "/config/faults/reference_infeasible.yaml");
  const std::unique_ptr<Controller> lmpc = make_controller("lmpc", s);
  const RunResult r = run_closed_loop(s, *lmpc);
  ASSERT_GT(r.summary.reference_limited_ticks, 0);
  EXPECT_TRUE(could_not_follow(r.summary));
  EXPECT_THAT(summary_table({&r}),
              HasSubstr("events: reference limited on " +
                        std::to_string(r.summary.reference_limited_ticks) + " ticks"));
  const RunResult hover = run_pid(neo_scenario(std::string(kHover) + "duration_s: 3\n"));
  EXPECT_FALSE(could_not_follow(hover.summary));
  EXPECT_EQ(run_events_text(hover.summary), "");
  EXPECT_THAT(summary_table({&hover}), Not(HasSubstr("events:")));
}

}  // namespace
}  // namespace mavmpc
