// Flying from the ground and back, and the start of a run: every controller takes off, flies the
// mission and lands below 0.5 m/s (config/scenarios/takeoff_mission_land.yaml); initial_state is
// validated and its default keeps the old start bit for bit; engagement in hover does not kick;
// the runner flies any Plant. About 20 s of CPU in all (three 24 s missions, NMPC the longest).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/experiment/closed_loop.hpp"
#include "mavmpc/experiment/controller_factory.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "mavmpc/sim/attitude_loop_plant.hpp"
#include "mavmpc/sim/multirotor_sim.hpp"
#include "support/command_checks.hpp"
#include "support/scenario_text.hpp"

namespace mavmpc {
namespace {

const std::string kScenarios = std::string(MAVMPC_SOURCE_DIR) + "/config/scenarios/";

using test::neo_scenario;

using test::fly;

class Mission : public ::testing::TestWithParam<const char*> {};

TEST_P(Mission, TakesOffFliesTheLoopAndLandsSoftly) {
  const Scenario s = load_scenario_file(kScenarios + "takeoff_mission_land.yaml");
  const RunResult r = fly(GetParam(), s);
  ASSERT_FALSE(r.summary.crashed) << r.summary.crash_reason;
  // Starts on the ground with the rotors idle; is flying at the loop's height after take-off.
  EXPECT_DOUBLE_EQ(r.ticks.front().truth.position_m.z(), 0.0);
  const auto at = [&](double t) { return r.ticks[static_cast<std::size_t>(t * 100.0)]; };
  EXPECT_NEAR(at(6.0).truth.position_m.z(), 1.5, 0.1);
  // Lands: one touchdown, softly, level, detected, rotors then idle for the rest of the run.
  EXPECT_TRUE(r.summary.landed);
  EXPECT_EQ(r.summary.touchdowns, 1);
  EXPECT_LT(r.summary.touchdown_speed_mps, 0.5);
  EXPECT_GT(r.summary.touchdown_speed_mps, 0.05);  // it did descend onto the ground
  EXPECT_LT(r.summary.touchdown_tilt_rad, 5.0 * kPi / 180.0);
  EXPECT_LT(r.summary.landed_time_s, s.duration_s - 1.0);
  const TickRecord& last = r.ticks.back();
  EXPECT_TRUE(last.landed);
  EXPECT_DOUBLE_EQ(last.truth.position_m.z(), 0.0);
  EXPECT_EQ(last.command.thrust_n, 0.0);
  // It flew the loop: the tracking figures cover the flight up to the landing.
  EXPECT_LT(r.summary.rmse.xyz, 0.1);
  EXPECT_LT(r.summary.max_error_m, 0.35);
}

INSTANTIATE_TEST_SUITE_P(EveryController, Mission, ::testing::Values("pid", "lmpc", "nmpc"));

TEST(InitialState, DefaultIsTheOldStartBitForBit) {
  const std::string body = R"(duration_s: 3
trajectory: {type: hover, position_m: [1, 2, 1.5], yaw_deg: 30}
)";
  const Scenario plain = neo_scenario(body);
  const Scenario explicit_start =
      neo_scenario(body +
                   "initial_state: {position_m: [1, 2, 1.5], velocity_mps: [0, 0, 0], "
                   "attitude_deg: [0, 0, 30]}\n");
  const RunResult a = fly("lmpc", plain), b = fly("lmpc", explicit_start);
  ASSERT_EQ(a.ticks.size(), b.ticks.size());
  for (std::size_t i = 0; i < a.ticks.size(); ++i) {
    ASSERT_EQ(a.ticks[i].truth.position_m, b.ticks[i].truth.position_m) << i;
    ASSERT_EQ(a.ticks[i].command.pitch_rad, b.ticks[i].command.pitch_rad) << i;
  }
}

TEST(InitialState, StartsWhereItSays) {
  const Scenario s = neo_scenario(R"(duration_s: 0.5
trajectory: {type: hover, position_m: [0, 0, 2]}
initial_state: {position_m: [0.3, 0, 2], velocity_mps: [1, 0, 0], attitude_deg: [5, 0, 10]}
)");
  const RunResult r = fly("pid", s);
  const VehicleState t0 = r.ticks.front().truth;
  EXPECT_DOUBLE_EQ(t0.position_m.x(), 0.3);
  EXPECT_DOUBLE_EQ(t0.velocity_mps.x(), 1.0);
  EXPECT_NEAR(euler_from_quaternion(t0.attitude).roll_rad, 5.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(euler_from_quaternion(t0.attitude).yaw_rad, 10.0 * kPi / 180.0, 1e-12);
  // On the ground: at the ground height, level, rotors idle; the hover reference lifts it off.
  const Scenario g = neo_scenario(R"(duration_s: 8
trajectory: {type: hover, position_m: [0, 0, 1]}
simulation: {ground: {height_m: 0.2}}
initial_state: {on_ground: true}
)");
  const RunResult rg = fly("lmpc", g);
  EXPECT_FALSE(rg.summary.crashed) << rg.summary.crash_reason;
  EXPECT_DOUBLE_EQ(rg.ticks.front().truth.position_m.z(), 0.2);
  EXPECT_NEAR(rg.ticks.back().truth.position_m.z(), 1.0, 0.05);
}

TEST(InitialState, ContradictionsAreErrorsNamingTheKey) {
  using ::testing::HasSubstr;
  const auto error_of = [](const std::string& body) {
    try {
      neo_scenario("duration_s: 1\ntrajectory: {type: hover, position_m: [0, 0, 1]}\n" + body);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error_of("initial_state: {on_ground: true, velocity_mps: [1, 0, 0]}\n"),
              HasSubstr("velocity_mps"));
  EXPECT_THAT(error_of("initial_state: {on_ground: true, attitude_deg: [10, 0, 0]}\n"),
              HasSubstr("attitude_deg"));
  EXPECT_THAT(error_of("initial_state: {on_ground: true, position_m: [0, 0, 1]}\n"),
              HasSubstr("ground height"));
  EXPECT_THAT(error_of("initial_state: {position_m: [0, 0, -1]}\n"), HasSubstr("below the ground"));
  EXPECT_THAT(
      error_of("initial_state: {on_ground: true}\nsimulation: {ground: {enabled: false}}\n"),
      HasSubstr("needs a ground"));
  EXPECT_THAT(error_of("initial_state: {on_grund: true}\n"), HasSubstr("on_grund"));
  EXPECT_THAT(error_of("simulation: {ground: {friction: -1}}\n"), HasSubstr("friction"));
}

TEST(GroundInTheRunner, AFallOntoTheGroundIsACrashNamingTheTouchdown) {
  // 0.3 m up and falling at 4 m/s: even full thrust (about 2 m/s^2 up on the NEO) cannot stop it.
  const Scenario s = neo_scenario(R"(duration_s: 2
trajectory: {type: hover, position_m: [0, 0, 1]}
initial_state: {position_m: [0, 0, 0.3], velocity_mps: [0, 0, -4]}
)");
  const RunResult r = fly("lmpc", s);
  ASSERT_TRUE(r.summary.crashed);
  EXPECT_THAT(r.summary.crash_reason, ::testing::HasSubstr("crashed on touchdown"));
  EXPECT_GT(r.summary.touchdown_speed_mps, 3.0);
  EXPECT_LT(r.summary.touchdown_speed_mps, 4.0);
  EXPECT_EQ(r.summary.touchdowns, 1);
}

// The kick at engagement: no disturbance, the NEO hovering, the LMPC engaging at t = 0. Without the
// engagement ramp the observer's first estimates (differentiated velocity noise) reach 3.7 N
// and the LMPC pitches by 14.6 deg; with it the command stays within 2 deg and the position
// within the odometry's noise level.
TEST(Engagement, HoverStartsWithoutAKick) {
  const Scenario s = load_scenario_file(kScenarios + "hover_no_wind.yaml");
  const RunResult r = fly("lmpc", s);
  double max_tilt_cmd = 0.0, max_excursion = 0.0;
  for (const TickRecord& t : r.ticks) {
    if (t.time_s > 3.0) break;
    max_tilt_cmd =
        std::max({max_tilt_cmd, std::abs(t.command.roll_rad), std::abs(t.command.pitch_rad)});
    max_excursion = std::max(max_excursion, (t.truth.position_m - t.reference.position_m).norm());
  }
  EXPECT_LT(max_tilt_cmd, 2.0 * kPi / 180.0);
  // The noise level: 3 sigma of the odometry's position noise over the three axes.
  EXPECT_LT(max_excursion, 3.0 * std::sqrt(3.0) * s.sensor.position_noise_m);

  // Without the ramp the same start kicks (so the test above measures the fix, not luck).
  Scenario raw = s;
  raw.engagement.ramp_s = 0.0;
  const RunResult k = fly("lmpc", raw);
  double kick = 0.0;
  for (const TickRecord& t : k.ticks) {
    if (t.time_s > 3.0) break;
    kick = std::max({kick, std::abs(t.command.roll_rad), std::abs(t.command.pitch_rad)});
  }
  EXPECT_GT(kick, 5.0 * kPi / 180.0);
}

TEST(Engagement, AConstantForceIsStillRejected) {
  // A 5 N push from t = 0: the ramp delays the observer's force by about its length, after which
  // the hover is offset free again.
  const Scenario s = neo_scenario(R"(duration_s: 8
trajectory: {type: hover, position_m: [0, 0, 1]}
disturbance: {force_n: [5, 0, 0]}
)");
  const RunResult r = fly("lmpc", s);
  ASSERT_FALSE(r.summary.crashed);
  const TickRecord& last = r.ticks.back();
  EXPECT_NEAR(last.external_force_est_n.x(), 5.0, 0.3);
  EXPECT_LT((last.truth.position_m - last.reference.position_m).norm(), 0.01);
}

// A disturbance present at engagement is not held back by the ramp: the paper's aggressive run
// starts in an 11 m/s wind (3.8 N on the NEO). The significance gate passes the estimate once the
// observer rates it as real (0.2-0.4 s), so the run flies as well as with no ramp at all (seeds
// 1-3: +4 %, +3.5 %, +5 %); the ramp alone costs about half again (2.95 -> 4.39 cm on seed 1).
// About 10 s of CPU (3 LMPC runs of 16 simulated s).
TEST(Engagement, AWindPresentAtEngagementIsNotHeldBack) {
  const Scenario gated = load_scenario_file(kScenarios + "aggressive_wind.yaml");
  ASSERT_GT(gated.engagement.ramp_s, 0.0);  // the shipped file flies the default
  Scenario no_ramp = gated;
  no_ramp.engagement.ramp_s = 0.0;
  Scenario ramp_only = gated;
  ramp_only.engagement.pass_sigma = 0.0;
  const double with_gate = fly("lmpc", gated).summary.rmse.xyz;
  const double without_ramp = fly("lmpc", no_ramp).summary.rmse.xyz;
  const double held_back = fly("lmpc", ramp_only).summary.rmse.xyz;
  EXPECT_LE(with_gate, 1.06 * without_ramp) << without_ramp << " -> " << with_gate;
  EXPECT_GT(held_back, 1.3 * without_ramp) << "the ramp alone must cost, or this measures nothing";
}

// A plant the runner has never heard of: the reduced model behind the Plant interface.
TEST(PlantInterface, TheRunnerFliesAnyPlant) {
  const Scenario s = neo_scenario(R"(duration_s: 6
trajectory: {type: circle, center_m: [0, 0, 1], radius_m: 1, speed_mps: 1, ramp_time_s: 1}
)");
  AttitudeLoopPlant reduced(s.vehicle, s.sim, s.wind, s.seed);
  auto c = make_controller("lmpc", s);
  const RunResult r = run_closed_loop(s, *c, reduced);
  EXPECT_FALSE(r.summary.crashed) << r.summary.crash_reason;
  EXPECT_LT(r.summary.rmse.xyz, 0.05);
  // And the default overload is the full simulator: the two runs differ.
  const RunResult full = fly("lmpc", s);
  EXPECT_NE(full.ticks.back().truth.position_m, r.ticks.back().truth.position_m);
  MultirotorSim sim(s.vehicle, s.sim, s.wind, s.seed);
  auto c2 = make_controller("lmpc", s);
  const RunResult same = run_closed_loop(s, *c2, sim);
  EXPECT_EQ(same.ticks.back().truth.position_m, full.ticks.back().truth.position_m);
}

}  // namespace
}  // namespace mavmpc
