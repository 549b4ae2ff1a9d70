// Fault scenarios: the strict `faults:` section, the injection, and the campaign over
// config/faults/ with its expected outcome for every controller.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/experiment/comparison.hpp"
#include "mavmpc/experiment/controller_factory.hpp"
#include "mavmpc/experiment/fault_campaign.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "support/command_checks.hpp"

namespace mavmpc {
namespace {

const std::string kConfig = std::string(MAVMPC_SOURCE_DIR) + "/config/scenarios/";
const std::string kFaults = std::string(MAVMPC_SOURCE_DIR) + "/config/faults/";

const char* kBase = R"(
vehicle: ../vehicles/neo.yaml
duration_s: 4
trajectory: {type: hover, position_m: [0, 0, 2]}
)";

Scenario parse(const std::string& faults) {
  return parse_scenario_yaml(std::string(kBase) + faults, "faults_test.yaml", kConfig);
}

std::string error_of(const std::string& faults) {
  try {
    parse(faults);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Faults, SectionIsParsedAndFoldedIntoTheScenario) {
  const Scenario s = parse(R"(
faults:
  odometry:
    drop_probability: 0.1
    gaps: [{start_s: 1, duration_s: 0.5}]
    extra_latency_s: 0.02
    latency_jitter_s: 0.01
    outliers: [{time_s: 2, offset_m: [1, 0, 0]}]
  model: {mass_scale: 0.8, time_constant_scale: 1.2, gain_scale: 0.9}
  gusts: [{start_s: 1, duration_s: 2, speed_mps: 10, direction: [0, 2, 0]}]
  rotor_failure: {time_s: 2.5, rotor: 3, detection_delay_s: 0.1}
  reference_jump: {time_s: 3, offset_m: [5, 0, 0]}
  assessment: {max_error_m: 1, recovery_band_m: 0.3}
  expect: {outcomes: [degraded], events: [stale_state]}
)");
  const FaultSettings& f = s.faults;
  EXPECT_TRUE(f.any());
  EXPECT_DOUBLE_EQ(f.drop_probability, 0.1);
  ASSERT_EQ(f.gaps.size(), 1u);
  EXPECT_DOUBLE_EQ(s.sensor.latency_s, 0.005 + 0.02);  // added to the sensor's
  EXPECT_DOUBLE_EQ(s.sensor.latency_jitter_s, 0.01);
  ASSERT_EQ(s.wind.gusts.size(), 1u);
  EXPECT_EQ(s.wind.gusts[0].velocity_mps, Vec3(0, 10, 0));  // direction normalised
  ASSERT_TRUE(f.rotor_failure.has_value());
  EXPECT_EQ(f.rotor_failure->rotor_index, 3);
  EXPECT_EQ(s.trajectory->sample(2.9).position_m, Vec3(0, 0, 2));
  EXPECT_EQ(s.trajectory->sample(3.0).position_m, Vec3(5, 0, 2));
  EXPECT_DOUBLE_EQ(f.recovery_from_s(), 3.0);  // the last timed fault: gust end, jump
  const VehicleParams m = model_vehicle(s.vehicle, f);
  EXPECT_DOUBLE_EQ(m.mass_kg, 0.8 * s.vehicle.mass_kg);
  EXPECT_DOUBLE_EQ(m.attitude_model.roll_time_constant_s,
                   1.2 * s.vehicle.attitude_model.roll_time_constant_s);
  EXPECT_DOUBLE_EQ(m.attitude_model.pitch_gain, 0.9 * s.vehicle.attitude_model.pitch_gain);
  EXPECT_EQ(f.expected_outcomes, std::vector<FaultOutcome>{FaultOutcome::kDegraded});
}

TEST(Faults, SectionIsStrict) {
  EXPECT_NE(error_of("faults: {odometry: {drop_probabilty: 0.1}}").find("drop_probabilty"),
            std::string::npos);
  EXPECT_NE(error_of("faults: {odometry: {drop_probability: 1.0}}").find("drop_probability"),
            std::string::npos);
  EXPECT_NE(error_of("faults: {model: {mass_scale: 3}}").find("mass_scale"), std::string::npos);
  EXPECT_NE(error_of("faults: {rotor_failure: {time_s: 1, rotor: 6}}").find("rotor"),
            std::string::npos);
  EXPECT_NE(error_of("faults: {gusts: [{start_s: 0, duration_s: 1, speed_mps: 5, direction: "
                     "[0, 0, 0]}]}")
                .find("direction"),
            std::string::npos);
  EXPECT_NE(error_of("faults: {expect: {outcomes: [fine]}}").find("fine"), std::string::npos);
  EXPECT_NE(error_of("faults: {expect: {events: [nope]}}").find("nope"), std::string::npos);
  EXPECT_NE(error_of("faults: {odometry: {extra_latency_s: 0.999}}").find("latency"),
            std::string::npos);
  EXPECT_NE(error_of("controller: {deadline_us: -1}").find("deadline_us"), std::string::npos);
  EXPECT_NE(error_of("controller: {stale_state_timeout_s: 0}").find("stale_state_timeout_s"),
            std::string::npos);
  EXPECT_NE(error_of("controller: {reference_governor: {max_position_error_m: 0}}")
                .find("max_position_error_m"),
            std::string::npos);
  EXPECT_NE(error_of("controller: {reference_governor: {infeasible_thrust_ratio: 0.9}}")
                .find("infeasible_thrust_ratio"),
            std::string::npos);
  EXPECT_NE(error_of("controller: {reference_governor: {max_error: 2}}").find("max_error"),
            std::string::npos);
  const Scenario g = parse(
      "controller: {reference_governor: {enabled: false, max_position_error_m: 5, "
      "infeasible_thrust_ratio: 2}}");
  EXPECT_FALSE(g.reference_governor.enabled);
  EXPECT_EQ(g.reference_governor.max_position_error_m, 5.0);
  EXPECT_EQ(g.reference_governor.infeasible_thrust_ratio, 2.0);
  EXPECT_TRUE(parse("").reference_governor.enabled);
}

TEST(Faults, InjectorDropsInGapsAndOffsetsOneMessagePerOutlier) {
  FaultSettings f;
  f.gaps.push_back({1.0, 0.5});
  f.outliers.push_back({2.0, Vec3(1, 0, 0)});
  OdometryFaultInjector inj(f, 7);
  int delivered = 0, offset = 0;
  for (int k = 0; k < 300; ++k) {
    const double t = 0.01 * k;
    VehicleState m;
    if (inj.deliver(t, &m)) {
      ++delivered;
      EXPECT_FALSE(t >= 1.0 && t < 1.5) << t;
      if (m.position_m.x() != 0.0) {
        ++offset;
        EXPECT_NEAR(t, 2.0, 1e-9);
      }
    }
  }
  EXPECT_EQ(inj.dropped(), 50);
  EXPECT_EQ(delivered, 250);
  EXPECT_EQ(offset, 1);
}

// Every shipped fault scenario for every controller: the program never fails, every command of
// every tick is finite and inside the limits, and each run ends as its scenario file expects (or
// as a documented known issue). One test, so CTest runs the campaign (about 5 s) once.
TEST(FaultCampaign, EveryFaultForEveryController) {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(kFaults)) {
    if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  std::vector<Scenario> scenarios;
  for (const std::string& f : files) scenarios.push_back(load_scenario_file(f));
  const std::vector<ComparisonJob> jobs = comparison_jobs(scenarios.size(), controller_names(), 1);
  const std::vector<RunResult> runs = run_comparison(scenarios, jobs, 2);
  std::vector<FaultRunAssessment> assessments;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    assessments.push_back(assess_fault_run(scenarios[jobs[i].scenario_index], runs[i]));
  }
  auto run = [&runs](const std::string& scenario, const std::string& c) -> const RunResult& {
    for (const RunResult& r : runs) {
      if (r.scenario == scenario && r.controller == c) return r;
    }
    throw std::runtime_error("no run " + scenario + "/" + c);
  };
  auto find = [&](const std::string& scenario, const std::string& c) {
    const RunResult* p = &run(scenario, c);
    return assessments[static_cast<std::size_t>(p - runs.data())];
  };

  // One scenario per fault of the issue.
  EXPECT_GE(scenarios.size(), 13u);
  ASSERT_EQ(runs.size(), 3 * scenarios.size());

  // Every command of every run finite and inside the limits; every run as expected.
  for (std::size_t i = 0; i < runs.size(); ++i) {
    SCOPED_TRACE(runs[i].scenario + "/" + runs[i].controller);
    test::expect_commands_within_limits(runs[i], scenarios[jobs[i].scenario_index].vehicle);
    EXPECT_FALSE(runs[i].ticks.empty());
    const FaultRunAssessment& a = assessments[i];
    EXPECT_TRUE(a.as_expected || a.known_issue) << to_string(a.outcome) << ": " << a.note;
  }

  for (const std::string& c : controller_names()) {
    SCOPED_TRACE(c);
    // A hexacopter survives the loss of a rotor.
    EXPECT_NE(find("rotor_loss_hexa", c).outcome, FaultOutcome::kCrashed);

    // The 0.5 s gap: stale from 0.2 s into it to its end, then the controller runs again.
    const RunResult& gap = run("odometry_gap_0p5s", c);
    EXPECT_GE(gap.summary.stale_state_ticks, 28);
    EXPECT_LE(gap.summary.stale_state_ticks, 33);
    bool after_gap_ok = false;
    for (const TickRecord& t : gap.ticks) {
      if (t.time_s > 5.0 && t.time_s < 5.18) {
        EXPECT_NE(t.status, ControllerStatus::kStaleState) << t.time_s;
      }
      if (t.time_s > 5.25 && t.time_s < 5.45) {
        EXPECT_EQ(t.status, ControllerStatus::kStaleState) << t.time_s;
      }
      if (t.time_s > 5.6) {
        EXPECT_NE(t.status, ControllerStatus::kStaleState) << t.time_s;
        after_gap_ok = after_gap_ok || t.status == ControllerStatus::kOk;
      }
    }
    EXPECT_TRUE(after_gap_ok);
    EXPECT_TRUE(std::isfinite(find("odometry_gap_0p5s", c).recovery_time_s));

    // The outlier is rejected and never reaches the controller.
    const RunResult& outlier = run("odometry_outlier_1m", c);
    EXPECT_EQ(outlier.summary.odometry_outliers, 1);
    for (const TickRecord& t : outlier.ticks) {
      EXPECT_LT((t.estimate.position_m - t.truth.position_m).norm(), 0.05) << t.time_s;
    }

    // The 20 m jump: the governor limits the set point, the vehicle keeps its altitude (2 m)
    // and arrives; the infeasible circle: detected, the position where it was seen is held.
    const RunResult& jump = run("reference_jump_20m", c);
    EXPECT_EQ(find("reference_jump_20m", c).outcome, FaultOutcome::kSurvived);
    EXPECT_GT(jump.summary.reference_limited_ticks, 100);
    double lowest = 1e9;
    for (const TickRecord& t : jump.ticks) lowest = std::min(lowest, t.truth.position_m.z());
    EXPECT_GT(lowest, 1.5);
    EXPECT_LT((jump.ticks.back().truth.position_m - Vec3(20, 0, 2)).norm(), 0.2);
    const RunResult& circle = run("reference_infeasible", c);
    EXPECT_FALSE(find("reference_infeasible", c).known_issue);
    EXPECT_GT(circle.summary.reference_limited_ticks, 900);
    const auto held = std::find_if(circle.ticks.begin(), circle.ticks.end(),
                                   [](const TickRecord& t) { return t.time_s >= 1.0; });
    ASSERT_NE(held, circle.ticks.end());
    for (auto t = held; t != circle.ticks.end(); ++t) {
      EXPECT_LT((t->truth.position_m - held->truth.position_m).norm(), 0.5) << t->time_s;
    }

    // After the trajectory's end the final point is held.
    const RunResult& end = run("trajectory_end", c);
    EXPECT_EQ(end.ticks.back().reference.velocity_mps, Vec3::Zero());
    EXPECT_LT((end.ticks.back().truth.position_m - Vec3(5, 0, 2)).norm(), 0.05);
  }
}

// 3 s of pid ticks at 100 Hz at hover thrust, x off the reference by error_m(t) [m].
template <typename Error>
RunResult hover_run(const Scenario& s, Error error_m) {
  RunResult r;
  r.scenario = "x";
  r.controller = "pid";
  for (int k = 0; k < 300; ++k) {
    TickRecord t;
    t.time_s = 0.01 * k;
    t.command.thrust_n = s.vehicle.hover_thrust_n();
    t.truth.position_m = Vec3(error_m(t.time_s), 0, 0);
    r.ticks.push_back(t);
  }
  return r;
}

TEST(FaultAssessment, ClassifiesAndTimesRecovery) {
  Scenario s = parse(
      "faults: {assessment: {max_error_m: 0.5, recovery_band_m: 0.1, "
      "recovery_from_s: 1}}");
  // Out of the 0.1 m band for 0.5 s from t = 1 s.
  RunResult r = hover_run(s, [](double t) { return (t >= 1.0 && t < 1.5) ? 0.3 : 0.0; });
  r.summary = summarize(s, r.ticks);
  FaultRunAssessment a = assess_fault_run(s, r);
  EXPECT_EQ(a.outcome, FaultOutcome::kSurvived);
  EXPECT_NEAR(a.recovery_time_s, 0.5, 1e-9);
  EXPECT_TRUE(a.as_expected);

  r.ticks.back().truth.position_m = Vec3(0.2, 0, 0);  // outside the band at the end
  r.summary = summarize(s, r.ticks);
  a = assess_fault_run(s, r);
  EXPECT_EQ(a.outcome, FaultOutcome::kDegraded);
  EXPECT_TRUE(std::isnan(a.recovery_time_s));
  EXPECT_TRUE(a.as_expected);  // by default survived or degraded
  EXPECT_EQ(a.note, "");

  r.ticks[100].command.roll_rad = 2.0;  // outside the limits
  r.summary.crashed = true;
  r.summary.crash_reason = "test";
  a = assess_fault_run(s, r);
  EXPECT_EQ(a.outcome, FaultOutcome::kCrashed);
  EXPECT_FALSE(a.commands_within_limits);
  EXPECT_FALSE(a.as_expected);
  EXPECT_EQ(a.note,
            "test; expected survived or degraded; a command was non-finite or outside the limits");
}

// The note (config/reports/fault_note.md) names each shortfall, and a known issue wraps it.
TEST(FaultAssessment, NoteNamesWhatWasNotAsExpected) {
  Scenario s = parse(
      "faults: {assessment: {max_error_m: 0.5, recovery_band_m: 0.1, recovery_from_s: 1}, "
      "expect: {outcomes: [survived, degraded], events: [deadline, stale_state], "
      "known_issues: [{controller: pid, outcome: crashed, note: \"it flips\"}]}}");
  RunResult r = hover_run(s, [](double) { return 0.0; });
  r.summary = summarize(s, r.ticks);
  r.summary.stale_state_ticks = 3;
  FaultRunAssessment a = assess_fault_run(s, r);
  EXPECT_EQ(a.outcome, FaultOutcome::kSurvived);
  EXPECT_FALSE(a.as_expected);
  EXPECT_FALSE(a.known_issue);  // a missing event is never a known issue
  EXPECT_EQ(a.note, "expected event(s) not seen: deadline");

  r.summary.deadline_misses = 1;
  r.summary.crashed = true;
  r.summary.crash_reason = "left the safety box";
  a = assess_fault_run(s, r);
  EXPECT_TRUE(a.known_issue);
  EXPECT_EQ(a.note, "known issue: it flips (left the safety box; expected survived or degraded)");

  r.summary.stale_state_ticks = 0;
  a = assess_fault_run(s, r);
  EXPECT_FALSE(a.known_issue);
  EXPECT_EQ(a.note,
            "left the safety box; expected survived or degraded; expected event(s) not seen: "
            "stale_state");
}

}  // namespace
}  // namespace mavmpc
