// Fault scenarios: the strict `faults:` section, the injection, and the campaign over
// config/faults/ with its expected outcome for every controller.
#include <gtest/gtest.h>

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
// as a documented known issue).
class FaultCampaign : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(kFaults)) {
      if (e.path().extension() == ".yaml") files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
    for (const std::string& f : files) scenarios_.push_back(load_scenario_file(f));
    jobs_ = comparison_jobs(scenarios_.size(), controller_names(), 1);
    runs_ = run_comparison(scenarios_, jobs_, 2);
    for (std::size_t i = 0; i < runs_.size(); ++i) {
      assessments_.push_back(assess_fault_run(scenarios_[jobs_[i].scenario_index], runs_[i]));
    }
  }
  static const FaultRunAssessment& find(const std::string& scenario, const std::string& c) {
    for (const FaultRunAssessment& a : assessments_) {
      if (a.scenario == scenario && a.controller == c) return a;
    }
    throw std::runtime_error("no run " + scenario + "/" + c);
  }
  static const RunResult& run(const std::string& scenario, const std::string& c) {
    for (const RunResult& r : runs_) {
      if (r.scenario == scenario && r.controller == c) return r;
    }
    throw std::runtime_error("no run " + scenario + "/" + c);
  }
  static inline std::vector<Scenario> scenarios_;
  static inline std::vector<ComparisonJob> jobs_;
  static inline std::vector<RunResult> runs_;
  static inline std::vector<FaultRunAssessment> assessments_;
};

TEST_F(FaultCampaign, ShipsOneScenarioPerFault) {
  EXPECT_GE(scenarios_.size(), 13u);
  EXPECT_EQ(runs_.size(), 3 * scenarios_.size());
}

TEST_F(FaultCampaign, EveryCommandOfEveryRunIsFiniteAndInsideTheLimits) {
  for (std::size_t i = 0; i < runs_.size(); ++i) {
    SCOPED_TRACE(runs_[i].scenario + "/" + runs_[i].controller);
    test::expect_commands_within_limits(runs_[i], scenarios_[jobs_[i].scenario_index].vehicle);
    EXPECT_FALSE(runs_[i].ticks.empty());
  }
}

TEST_F(FaultCampaign, EveryRunEndsAsItsScenarioExpects) {
  for (const FaultRunAssessment& a : assessments_) {
    EXPECT_TRUE(a.as_expected || a.known_issue)
        << a.scenario << "/" << a.controller << ": " << to_string(a.outcome) << ": " << a.note;
  }
}

TEST_F(FaultCampaign, HexacopterNeverCrashesOnRotorLoss) {
  for (const std::string& c : controller_names()) {
    EXPECT_NE(find("rotor_loss_hexa", c).outcome, FaultOutcome::kCrashed) << c;
  }
}

TEST_F(FaultCampaign, GapTriggersTheWatchdogWhichThenLetsGo) {
  for (const std::string& c : controller_names()) {
    const RunResult& r = run("odometry_gap_0p5s", c);
    // Stale from 0.2 s into the gap to its end (plus the tick the data needs to arrive).
    EXPECT_GE(r.summary.stale_state_ticks, 28) << c;
    EXPECT_LE(r.summary.stale_state_ticks, 33) << c;
    bool after_gap_ok = false;
    for (const TickRecord& t : r.ticks) {
      if (t.time_s > 5.0 && t.time_s < 5.18) {
        EXPECT_NE(t.status, ControllerStatus::kStaleState);
      }
      if (t.time_s > 5.25 && t.time_s < 5.45) {
        EXPECT_EQ(t.status, ControllerStatus::kStaleState) << c << " " << t.time_s;
      }
      if (t.time_s > 5.6 && t.status == ControllerStatus::kOk) after_gap_ok = true;
      if (t.time_s > 5.6) {
        EXPECT_NE(t.status, ControllerStatus::kStaleState) << c << t.time_s;
      }
    }
    EXPECT_TRUE(after_gap_ok) << c;
    EXPECT_TRUE(std::isfinite(find("odometry_gap_0p5s", c).recovery_time_s)) << c;
  }
}

TEST_F(FaultCampaign, OutlierIsRejectedAndNeverReachesTheController) {
  for (const std::string& c : controller_names()) {
    const RunResult& r = run("odometry_outlier_1m", c);
    EXPECT_EQ(r.summary.odometry_outliers, 1) << c;
    for (const TickRecord& t : r.ticks) {
      EXPECT_LT((t.estimate.position_m - t.truth.position_m).norm(), 0.05) << c << t.time_s;
    }
  }
}

TEST_F(FaultCampaign, TrajectoryEndHoldsTheFinalPoint) {
  for (const std::string& c : controller_names()) {
    const RunResult& r = run("trajectory_end", c);
    const TickRecord& last = r.ticks.back();
    EXPECT_EQ(last.reference.velocity_mps, Vec3::Zero());
    EXPECT_LT((last.truth.position_m - Vec3(5, 0, 2)).norm(), 0.05) << c;
  }
}

TEST(FaultAssessment, ClassifiesAndTimesRecovery) {
  Scenario s = parse(
      "faults: {assessment: {max_error_m: 0.5, recovery_band_m: 0.1, "
      "recovery_from_s: 1}}");
  RunResult r;
  r.scenario = "x";
  r.controller = "pid";
  for (int k = 0; k < 300; ++k) {
    TickRecord t;
    t.time_s = 0.01 * k;
    t.command.thrust_n = s.vehicle.hover_thrust_n();
    const double e = (t.time_s >= 1.0 && t.time_s < 1.5) ? 0.3 : 0.0;  // out for 0.5 s
    t.truth.position_m = Vec3(e, 0, 0);
    r.ticks.push_back(t);
  }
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

  r.ticks[100].command.roll_rad = 2.0;  // outside the limits
  r.summary.crashed = true;
  r.summary.crash_reason = "test";
  a = assess_fault_run(s, r);
  EXPECT_EQ(a.outcome, FaultOutcome::kCrashed);
  EXPECT_FALSE(a.commands_within_limits);
  EXPECT_FALSE(a.as_expected);
}

}  // namespace
}  // namespace mavmpc
