// Scenario files: the shipped ones load with the paper's settings; typos and bad values are
// rejected naming the file, the line and the key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "mavmpc/trajectory/mission_trajectory.hpp"
#include "mavmpc/trajectory/trajectory_stats.hpp"

namespace mavmpc {
namespace {

using ::testing::HasSubstr;

const std::string kScenarios = std::string(MAVMPC_SOURCE_DIR) + "/config/scenarios/";
const std::string kConfigDir = kScenarios;  // relative vehicle paths resolve from here

const char* kMinimal = R"(vehicle: ../vehicles/neo.yaml
duration_s: 5
trajectory:
  type: hover
  position_m: [0, 0, 1]
)";

std::string error_of(const std::string& text) {
  try {
    parse_scenario_yaml(text, "test.yaml", kConfigDir);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return "";
}

TEST(Scenario, ShippedPaperScenariosLoad) {
  for (const char* name :
       {"hover_no_wind", "hover_wind", "step_x", "step_x_large", "aggressive_wind"}) {
    const Scenario s = load_scenario_file(kScenarios + name + ".yaml");
    EXPECT_EQ(s.reference_governor.enabled, std::string(name) != "step_x_large") << name;
    EXPECT_EQ(s.name, name);
    EXPECT_EQ(s.control_rate_hz, 100.0);  // the paper's controller rate
    EXPECT_EQ(s.vehicle.name, "neo");
    EXPECT_FALSE(s.description.empty());
  }
  const Scenario wind = load_scenario_file(kScenarios + "hover_wind.yaml");
  EXPECT_NEAR(wind.wind.mean_mps.norm(), 11.0, 1e-12);
  const Scenario step = load_scenario_file(kScenarios + "step_x.yaml");
  ASSERT_TRUE(step.step.has_value());
  EXPECT_EQ(step.step->axis, 0);
  EXPECT_GT(step.step->to_m - step.step->from_m, 0.5);

  // The aggressive trajectory is aggressive: peak speed >= 3 m/s, acceleration >= 4 m/s^2,
  // flown in an 11 m/s wind with turbulence.
  const Scenario agg = load_scenario_file(kScenarios + "aggressive_wind.yaml");
  const TrajectoryPeaks peaks = trajectory_peaks(*agg.trajectory, agg.duration_s);
  EXPECT_GE(peaks.max_speed_mps, 3.0);
  EXPECT_GE(peaks.max_acceleration_mps2, 4.0);
  EXPECT_NEAR(agg.wind.mean_mps.norm(), 11.0, 1e-12);
  EXPECT_GT(agg.wind.turbulence_intensity_mps, 0.0);
  EXPECT_LE(agg.trajectory->duration_s(), agg.duration_s);
}

// The ArduPilot flights take off, hover, step and land in one scenario: the step happens on the
// mission's clock, after the take-off (its metrics are measured from there).
TEST(Scenario, ATakeOffBeforeAStepShiftsTheStepToTheMissionClock) {
  const std::string dir = std::string(MAVMPC_SOURCE_DIR) + "/config/ardupilot/";
  const Scenario s = load_scenario_file(dir + "hover_step.yaml");
  ASSERT_TRUE(s.step.has_value());
  const auto* mission = dynamic_cast<const MissionTrajectory*>(s.trajectory.get());
  ASSERT_NE(mission, nullptr);
  EXPECT_GT(mission->mission_start_s(), 3.0);  // 1.5 m at 0.5 m/s, then 2 s of hold
  EXPECT_NEAR(s.step->step_time_s, mission->mission_start_s() + 20.0, 1e-12);
  EXPECT_NEAR(s.trajectory->sample(s.step->step_time_s - 0.01).position_m.x(), 0.0, 1e-12);
  EXPECT_NEAR(s.trajectory->sample(s.step->step_time_s + 0.01).position_m.x(), 2.0, 1e-12);
  EXPECT_EQ(s.trajectory->phase(0.0), TrajectoryPhase::kTakeoff);
  EXPECT_EQ(s.trajectory->phase(s.duration_s), TrajectoryPhase::kLanding);
  const Scenario circle = load_scenario_file(dir + "circle.yaml");
  EXPECT_EQ(circle.vehicle.name, "arducopter_sitl_quad");
  ASSERT_TRUE(circle.vehicle.mavlink.has_value());
  EXPECT_EQ(circle.vehicle.mavlink->thrust_model_factor, 0.0);
}

TEST(Scenario, MinimalScenarioUsesDocumentedDefaults) {
  const Scenario s = parse_scenario_yaml(kMinimal, "dir/minimal.yaml", kConfigDir);
  EXPECT_EQ(s.name, "minimal");
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.control_rate_hz, 100.0);
  EXPECT_EQ(s.sim.rate_hz, 1000.0);
  EXPECT_EQ(s.wind.mean_mps.norm(), 0.0);
  EXPECT_FALSE(s.step.has_value());
}

TEST(Scenario, InlineVehicleAndControllerSettings) {
  const std::string text = R"(duration_s: 2
vehicle:
  name: inline_quad
  mass_kg: 1.0
  inertia_kgm2: [0.0049, 0.0049, 0.0088]
  layout: quad_x
  arm_length_m: 0.17
  thrust_constant: 8.54858e-6
  moment_constant_m: 0.016
  motor_time_constant_s: 0.0125
  rotor_speed_min_radps: 100
  rotor_speed_max_radps: 838
  rotor_drag_coefficient: 0.012
  attitude_model: {roll_time_constant_s: 0.12, pitch_time_constant_s: 0.12, roll_gain: 1, pitch_gain: 1}
  limits: {roll_max_deg: 35, pitch_max_deg: 35, yaw_rate_max_deg_s: 120, thrust_min_n: 3, thrust_max_n: 20}
  attitude_controller: {rate_hz: 1000, roll_p: 10, pitch_p: 10, roll_command_scale: 1, pitch_command_scale: 1, rate_p_roll: 35, rate_p_pitch: 35, rate_p_yaw: 12}
trajectory: {type: hover, position_m: [0, 0, 1]}
controller:
  pid: {position_p: [2, 2, 2], tilt_max_deg: 30}
)";
  const Scenario s = parse_scenario_yaml(text, "inline.yaml", kConfigDir);
  EXPECT_EQ(s.vehicle.name, "inline_quad");
  EXPECT_EQ(s.vehicle.rotors.size(), 4u);
  EXPECT_EQ(s.pid.position_p, Vec3(2, 2, 2));
  EXPECT_NEAR(s.pid.tilt_max_rad, 30.0 * kPi / 180.0, 1e-12);
}

// An inline vehicle's errors name the scenario file, the line and the key under `vehicle:`; the
// vehicle file's ranges are VehicleParams::validate()'s, like a vehicle built in code.
TEST(Scenario, InlineVehicleErrorsNameTheLineUnderVehicle) {
  const std::string head =
      "duration_s: 5\ntrajectory: {type: hover, position_m: [0, 0, 1]}\nvehicle:\n"
      "  name: v\n  mass_kg: 3.42\n  inertia_kgm2: [0.0609, 0.0688, 0.129]\n  layout: hexa_x\n"
      "  arm_length_m: 0.2895\n  thrust_constant: 1.269e-5\n  moment_constant_m: 0.016754\n"
      "  motor_time_constant_s: 0.0182\n  rotor_speed_min_radps: 100.0\n"
      "  rotor_speed_max_radps: 1047.2\n  rotor_drag_coefficient: 0.01\n"
      "  attitude_model: {roll_time_constant_s: 0.19, pitch_time_constant_s: 0.17, "
      "roll_gain: 0.91, pitch_gain: 0.96}\n"
      "  attitude_controller: {rate_hz: 1000, roll_p: 5, pitch_p: 6, roll_command_scale: 0.91, "
      "pitch_command_scale: 0.96, rate_p_roll: 30, rate_p_pitch: 30, rate_p_yaw: 10}\n"
      "  limits:\n    roll_max_deg: 45\n    pitch_max_deg: 45\n    yaw_rate_max_deg_s: 90\n";
  EXPECT_NO_THROW(parse_scenario_yaml(head + "    thrust_min_n: 13.5\n    thrust_max_n: 40.3\n",
                                      "test.yaml", kConfigDir));
  EXPECT_THAT(
      error_of(head + "    thrust_min_n: -1\n    thrust_max_n: 40.3\n"),
      HasSubstr("test.yaml:21: 'vehicle.limits.thrust_min_n' = -1: must be in [0, 100000]"));
  // A rule over the whole vehicle: the line and path of the `vehicle:` mapping.
  EXPECT_THAT(error_of(head + "    thrust_min_n: 35\n    thrust_max_n: 40.3\n"),
              HasSubstr("test.yaml:4: 'vehicle': hover thrust m g = 33.5502 N is outside the "
                        "thrust range [35, 40.3] N"));
}

// A scenario's parts built in code get the checks a file gets.
TEST(Scenario, SettingsBuiltInCodeGetTheFilesChecks) {
  InitialState is;
  is.attitude = EulerAngles{0.0, 95.0 * kPi / 180.0, 0.0};
  EXPECT_THROW(is.validate(), ConfigError);
  is.attitude = EulerAngles{0.0, 0.1, 0.0};
  is.on_ground = true;
  EXPECT_THROW(is.validate(), ConfigError);
  is.on_ground = false;
  EXPECT_NO_THROW(is.validate());
  SafetyLimits safety;
  safety.min_altitude_m = -2e4;
  EXPECT_THROW(safety.validate("code"), ConfigError);
}

TEST(Scenario, TyposAndBadValuesAreRejectedNamingTheKey) {
  const std::string base = kMinimal;
  struct Case {
    std::string text;
    std::vector<std::string> must_contain;
  };
  const std::vector<Case> cases = {
      {base + "durration_s: 3\n", {"test.yaml:6", "unknown key 'durration_s'"}},
      {base + "wind:\n  mean_mp: [1, 0, 0]\n", {"unknown key 'wind.mean_mp'"}},
      {base + "controller:\n  pid:\n    position_pp: [1, 1, 1]\n",
       {"unknown key 'controller.pid.position_pp'"}},
      {base + "controller:\n  pidd: {}\n", {"unknown key 'controller.pidd'"}},
      {base + "sensor:\n  latency_s: -1\n", {"sensor.latency_s", "-1"}},
      {base + "control_rate_hz: 300\n", {"control_rate_hz", "300", "divide"}},
      {base + "seed: -4\n", {"seed", "-4"}},
      {base + "seed: 1.5\n", {"seed", "whole number"}},
      {base + "metrics:\n  start_s: 9\n", {"metrics.start_s", "9"}},
      {base + "safety:\n  max_tilt_deg: 0\n", {"safety.max_tilt_deg"}},
      // Ranges live in validate() only; the reader rethrows its error at the field's line.
      {base + "controller:\n  lmpc:\n    dt_s: 0.1\n    q_position: [1, -2, 3]\n",
       {"test.yaml:9: 'controller.lmpc.q_position[1]' = -2: must be >= 0"}},
      {base + "controller:\n  lmpc:\n    horizon_steps: 0\n",
       {"test.yaml:8: 'controller.lmpc.horizon_steps' = 0: must be in [1, 200]"}},
      {base + "controller:\n  nmpc:\n    integrator_substeps: 101\n",
       {"test.yaml:8: 'controller.nmpc.integrator_substeps' = 101: must be in [1, 100]"}},
      {base + "controller:\n  pid:\n    tilt_max_deg: 95\n",
       {"test.yaml:8: 'controller.pid.tilt_max_deg' = 95: must be in (0, 90)"}},
      {base + "controller:\n  deadline_us: -5\n",
       {"test.yaml:7: 'controller.deadline_us' = -5: must be in [0, 1000000]"}},
      {base + "controller:\n  stale_state_timeout_s: 11\n",
       {"test.yaml:7: 'controller.stale_state_timeout_s' = 11: must be in (0, 10]"}},
      {base + "observer:\n  integral:\n    limit_n: -1\n",
       {"test.yaml:8: 'observer.integral.limit_n' = -1: must be in [0, 100000]"}},
      {base + "observer:\n  engagement_ramp_s: 20\n",
       {"test.yaml:7: 'observer.engagement_ramp_s' = 20: must be in [0, 10]"}},
      {base + "safety:\n  max_position_error_m: 5\n  min_altitude_m: 1e5\n",
       {"test.yaml:8: 'safety.min_altitude_m' = 100000: must be in [-10000, 10000]"}},
      {base + "metrics:\n  start_s: 9\n",
       {"test.yaml:7: 'metrics.start_s' = 9: must be in [0, 5)"}},
      {base + "control_rate_hz: 0.5\n",
       {"test.yaml:6: 'control_rate_hz' = 0.5: must be in [1, 1000]"}},
      {base + "disturbance:\n  force_n: [0, 0, 2e5]\n",
       {"test.yaml:7: 'disturbance.force_n[2]' = 200000: must be in [-100000, 100000]"}},
      {base + "initial_state:\n  position_m: [0, 0, 1]\n  attitude_deg: [0, 95, 0]\n",
       {"test.yaml:8: 'initial_state.attitude_deg' pitch = 95 deg: must be in (-90, 90)"}},
      {base + "predictor:\n  max_prediction_s: 2\n",
       {"test.yaml:7: 'predictor.max_prediction_s' = 2: must be in (0, 1]"}},
      {base + "landing_detector:\n  hold_s: 20\n",
       {"test.yaml:7: 'landing_detector.hold_s' = 20: must be in (0, 10]"}},
      {base + "sensor:\n  latency_s: 0.5\n  latency_jitter_s: 0.7\n",
       {"test.yaml:8: 'sensor.latency_jitter_s' = 0.7: must be in [0, 0.5]"}},
      {base + "wind:\n  gusts:\n    - start_s: 2\n      duration_s: -1\n"
              "      velocity_mps: [0, 0, 0]\n",
       {"test.yaml:9: 'wind.gusts[0].duration_s' = -1: must be in (0, 1000000]"}},
      {base + "faults:\n  odometry:\n    gaps:\n      - {start_s: 1, duration_s: 0}\n",
       {"test.yaml:9: 'faults.odometry.gaps[0].duration_s' = 0: must be in (0, 10000]"}},
      {base + "faults:\n  reference_jump:\n    time_s: 1\n    offset_m: [0, 5000, 0]\n",
       {"test.yaml:9: 'faults.reference_jump.offset_m[1]' = 5000: must be in [-1000, 1000]"}},
      {base + "faults:\n  rotor_failure:\n    time_s: 1\n    rotor: 7\n",
       {"test.yaml:9: 'faults.rotor_failure.rotor' = 7: must be in [0, 5]"}},
      {base + "faults:\n  gusts:\n    - start_s: 1\n      duration_s: 2e6\n"
              "      speed_mps: 3\n      direction: [1, 0, 0]\n",
       {"test.yaml:9: 'faults.gusts[0].duration_s' = 2000000: must be in (0, 1000000]"}},
      {"vehicle: ../vehicles/neo.yaml\nduration_s: 30\nsimulation:\n  ground: {enabled: true}\n"
       "trajectory:\n  type: hover\n  position_m: [0, 0, 1]\n  takeoff:\n    speed_mps: 9\n",
       {"test.yaml:9: 'trajectory.takeoff.speed_mps' = 9: must be in (0, 5]"}},
      {"vehicle: ../vehicles/neo.yaml\nduration_s: 5\ntrajectory:\n  type: circle\n"
       "  center_m: [0, 0, 1]\n  radius_m: 2e4\n  speed_mps: 1\n",
       {"test.yaml:6: 'trajectory.radius_m' = 20000: must be in (0, 10000]"}},
      {"duration_s: 5\ntrajectory: {type: hover, position_m: [0, 0, 1]}\n", {"vehicle"}},
      {"vehicle: ../vehicles/neo.yaml\ntrajectory: {type: hover, position_m: [0, 0, 1]}\n",
       {"duration_s", "missing"}},
      {"vehicle: ../vehicles/nope.yaml\nduration_s: 1\ntrajectory: {type: hover, position_m: [0, "
       "0, 1]}\n",
       {"nope.yaml", "cannot open"}},
      {"vehicle: ../vehicles/neo.yaml\nduration_s: 1\ntrajectory: {type: hoover}\n",
       {"trajectory.type", "hoover"}},
  };
  for (const Case& c : cases) {
    const std::string msg = error_of(c.text);
    for (const std::string& s : c.must_contain) EXPECT_THAT(msg, HasSubstr(s)) << c.text;
  }
}

}  // namespace
}  // namespace mavmpc
