// Scenario files: the shipped ones load with the paper's settings; typos and bad values are
// rejected naming the file, the line and the key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/experiment/scenario.hpp"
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
