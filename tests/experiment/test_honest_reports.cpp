// A run is never reported as "ok" when it was not: a vehicle that cannot hold its reference, a
// yaw reference beyond the yaw-rate limit, the hardest touchdown of a landing, a landing's error
// without the part of its reference below the ground, references below the ground, a start away
// from the reference that is not a loss of altitude, and the LMPC's turning-heading warning.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/experiment/closed_loop.hpp"
#include "mavmpc/experiment/results_io.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "support/scenario_text.hpp"

namespace mavmpc {
namespace {

using test::fly;
using test::neo_scenario;
using ::testing::AllOf;
using ::testing::HasSubstr;

// The shipped 2 m step (step_x.yaml) on a NEO made heavier than its vehicle file, for plant and
// controllers alike (a user's vehicle file with a larger mass_kg).
Scenario heavy_neo_step(double mass_kg) {
  Scenario s = load_scenario_file(test::shipped_scenario_dir() + "step_x.yaml");
  s.vehicle.mass_kg = mass_kg;
  s.validate();
  return s;
}

TEST(HonestReport, HeavyNeoThatSinksBelowItsReferenceCouldNotFollowWhateverTheController) {
  // Hover takes 98.6 % (4.05 kg) and 99.8 % (4.10 kg) of the NEO's 40.3 N: on the step the LMPC
  // sinks about 66 cm at 4.05 kg, the NMPC to the ground at 4.10 kg, neither crashing.
  for (const auto& [controller, mass_kg] : {std::pair{"lmpc", 4.05}, std::pair{"nmpc", 4.10}}) {
    const RunResult r = fly(controller, heavy_neo_step(mass_kg));
    SCOPED_TRACE(controller);
    double lowest_z = 1.0;
    for (const TickRecord& t : r.ticks) lowest_z = std::min(lowest_z, t.truth.position_m.z());
    ASSERT_LT(lowest_z, 1.0 - 0.3) << "the case no longer sinks: the test needs a heavier NEO";
    EXPECT_FALSE(r.summary.crashed) << r.summary.crash_reason;
    EXPECT_GT(r.summary.sink_ticks, 100);
    EXPECT_NEAR(r.summary.max_sink_m, 1.0 - lowest_z, 0.02);
    EXPECT_TRUE(could_not_follow(r.summary));
    EXPECT_THAT(run_events_text(r.summary), HasSubstr("below the reference height"));
    EXPECT_THAT(results_json(r),
                HasSubstr("\"sink_ticks\": " + std::to_string(r.summary.sink_ticks)));
  }
  // The shipped NEO holds its height on the same step: nothing to report.
  const RunResult normal = fly("lmpc", heavy_neo_step(3.42));
  EXPECT_EQ(normal.summary.sink_ticks, 0);
  EXPECT_FALSE(could_not_follow(normal.summary));
}

TEST(HonestReport, YawReferenceFasterThanTheYawRateLimitCouldNotFollow) {
  // Tangent heading on a 1 m circle at 2 m/s turns at 2 rad/s; the NEO's limit is pi/2 rad/s.
  const std::string circle =
      "trajectory: {type: circle, center_m: [0, 0, 1.5], radius_m: 1, speed_mps: 2, "
      "ramp_time_s: 1, yaw_mode: tangent}\nduration_s: 4\n";
  const RunResult r = fly("pid", neo_scenario(circle));
  EXPECT_GT(r.summary.yaw_rate_infeasible_ticks, 100);  // 3 s beyond the ramp
  EXPECT_TRUE(could_not_follow(r.summary));
  EXPECT_THAT(run_events_text(r.summary), HasSubstr("yaw-rate limit"));
  const std::string slow =
      "trajectory: {type: circle, center_m: [0, 0, 1.5], radius_m: 1, speed_mps: 1, "
      "ramp_time_s: 1, yaw_mode: tangent}\nduration_s: 4\n";
  EXPECT_EQ(fly("pid", neo_scenario(slow)).summary.yaw_rate_infeasible_ticks, 0);
}

// A slow 0.3 m circle at 1.5 m for 2 s, then a landing at speed_mps.
Scenario circle_then_land(double speed_mps) {
  return neo_scenario(
      "trajectory: {type: circle, center_m: [0, 0, 1.5], radius_m: 0.3, speed_mps: 0.3, "
      "ramp_time_s: 0.5, duration_s: 2, land: {speed_mps: " +
      std::to_string(speed_mps) + ", acceleration_mps2: 4, hold_s: 1}}\nduration_s: 12\n");
}

TEST(HonestReport, TheHardestTouchdownOfALandingIsReportedNotTheLast) {
  // At 2 m/s the LMPC's first touchdown is hard enough to hop; the second is gentle.
  const RunResult r = fly("lmpc", circle_then_land(2.0));
  ASSERT_FALSE(r.summary.crashed) << r.summary.crash_reason;
  ASSERT_GE(r.summary.touchdowns, 2) << "no hop: the test needs a harder landing";
  EXPECT_GT(r.summary.hardest_touchdown_speed_mps, 0.5);
  EXPECT_GT(r.summary.hardest_touchdown_speed_mps, 2.0 * r.summary.touchdown_speed_mps);
  EXPECT_THAT(results_json(r), HasSubstr("\"hardest_touchdown_speed_mps\""));
  EXPECT_THAT(summary_table({&r}), HasSubstr("hardest"));
}

TEST(HonestReport, ALandingsErrorLeavesOutItsReferenceBelowTheGround) {
  const Scenario s = circle_then_land(0.3);
  const RunResult r = fly("pid", s);
  ASSERT_TRUE(r.summary.landed);
  // The reference aims below the ground (land.below_ground_m) to press the vehicle down; the
  // vehicle stops on the ground, which is where its error is measured from.
  double lowest_ref = 1.0;
  for (const TickRecord& t : r.ticks) lowest_ref = std::min(lowest_ref, t.reference.position_m.z());
  ASSERT_LT(lowest_ref, -0.05);
  EXPECT_LT(r.summary.max_error_m, 0.08);
}

TEST(HonestReport, AReferenceBelowTheGroundIsRefusedAtLoad) {
  try {
    neo_scenario("trajectory: {type: hover, position_m: [0, 0, -1]}\nduration_s: 2\n");
    FAIL() << "a hover 1 m under the ground was accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("test.yaml:2: 'trajectory'"), HasSubstr("z = -1 m"),
                                HasSubstr("below the ground at 0 m")));
  }
  // Without a ground there is nothing to be below.
  EXPECT_NO_THROW(neo_scenario(
      "trajectory: {type: hover, position_m: [0, 0, -1]}\nduration_s: 2\nsimulation: {ground: "
      "{enabled: false}}\n"));
}

TEST(HonestReport, StartingBelowTheReferenceIsNotALossOfAltitude) {
  // On the ground without a take-off, and 1.2 m under the reference in the air: the vehicle
  // climbs to it; it never reached the reference, so it cannot have lost altitude.
  for (const char* start :
       {"initial_state: {on_ground: true}\n", "initial_state: {position_m: [0, 0, 0.8]}\n"}) {
    SCOPED_TRACE(start);
    const RunResult r = fly(
        "pid", neo_scenario("trajectory: {type: hover, position_m: [0, 0, 2]}\nduration_s: 6\n" +
                            std::string(start)));
    EXPECT_FALSE(r.summary.crashed) << r.summary.crash_reason;
    EXPECT_NEAR(r.ticks.back().truth.position_m.z(), 2.0, 0.1);
    EXPECT_EQ(r.summary.sink_ticks, 0);
  }
}

TEST(HonestReport, LmpcWithATurningHeadingIsWarnedAbout) {
  const Scenario turning = neo_scenario(
      "trajectory: {type: circle, center_m: [0, 0, 1.5], radius_m: 1, speed_mps: 1, "
      "ramp_time_s: 1, yaw_mode: tangent}\nduration_s: 4\n");
  const std::vector<std::string> w = run_warnings(turning, "lmpc");
  ASSERT_EQ(w.size(), 1u);
  EXPECT_THAT(
      w[0], AllOf(HasSubstr("lmpc"), HasSubstr("1 rad/s"), HasSubstr("eq. 6"), HasSubstr("nmpc")));
  EXPECT_TRUE(run_warnings(turning, "nmpc").empty());
  const Scenario fixed = neo_scenario(
      "trajectory: {type: circle, center_m: [0, 0, 1.5], radius_m: 1, speed_mps: 1, "
      "ramp_time_s: 1}\nduration_s: 4\n");
  EXPECT_TRUE(run_warnings(fixed, "lmpc").empty());
}

}  // namespace
}  // namespace mavmpc
