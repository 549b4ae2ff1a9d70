// The command-smoothness metric (RMS tick-to-tick command change) against values computed by
// hand, on the signal function and through the run summary of a hand-made log.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/experiment/closed_loop.hpp"
#include "mavmpc/experiment/results_io.hpp"
#include "mavmpc/flight/metrics.hpp"
#include "mavmpc/trajectory/hover_trajectory.hpp"

namespace mavmpc {
namespace {

TEST(CommandSmoothness, RmsOfTickToTickChanges) {
  const std::vector<double> t = {0.00, 0.01, 0.02, 0.03, 0.04};
  const std::vector<double> roll = {0.00, 0.01, -0.01, 0.02, 0.02};
  const std::vector<double> pitch = {0.10, 0.10, 0.10, 0.10, 0.14};
  const std::vector<double> thrust = {33.0, 34.0, 33.0, 33.0, 33.0};
  const CommandSmoothness c = command_smoothness(t, roll, pitch, thrust, 0.0, 1.0);
  // Roll changes 0.01, -0.02, 0.03, 0: sqrt(14e-4 / 4); pitch 0, 0, 0, 0.04: sqrt(16e-4 / 4);
  // thrust 1, -1, 0, 0: sqrt(2 / 4); pooled roll/pitch sqrt(30e-4 / 8).
  EXPECT_EQ(c.pairs, 4);
  EXPECT_NEAR(c.roll_rad, std::sqrt(14e-4 / 4), 1e-15);
  EXPECT_NEAR(c.pitch_rad, 0.02, 1e-15);
  EXPECT_NEAR(c.roll_pitch_rad, std::sqrt(30e-4 / 8), 1e-15);
  EXPECT_NEAR(c.thrust_n, std::sqrt(0.5), 1e-15);

  // Only pairs with both samples inside the window: [0.015, 0.035] keeps the pair (0.02, 0.03).
  const CommandSmoothness w = command_smoothness(t, roll, pitch, thrust, 0.015, 0.035);
  EXPECT_EQ(w.pairs, 1);
  EXPECT_NEAR(w.roll_rad, 0.03, 1e-15);
  EXPECT_NEAR(w.pitch_rad, 0.0, 1e-15);
  EXPECT_NEAR(w.thrust_n, 0.0, 1e-15);

  const CommandSmoothness none = command_smoothness({0.0}, {0.1}, {0.1}, {30.0}, 0.0, 1.0);
  EXPECT_EQ(none.pairs, 0);
  EXPECT_TRUE(std::isnan(none.roll_pitch_rad));
  EXPECT_THROW(command_smoothness(t, roll, pitch, {1.0}, 0.0, 1.0), ConfigError);
}

TEST(CommandSmoothness, RunSummaryAndResultsJsonOfAHandMadeLog) {
  Scenario s =
      load_scenario_file(std::string(MAVMPC_SOURCE_DIR) + "/config/scenarios/hover_no_wind.yaml");
  s.trajectory = std::make_shared<HoverTrajectory>(Vec3(0, 0, 1), 0.0);
  s.metrics_start_s = 0.01;  // the first tick is outside the window
  std::vector<TickRecord> ticks(4);
  const double roll[4] = {0.5, 0.00, 0.02, -0.02};  // the 0.5 is outside the window
  const double pitch[4] = {0.0, 0.01, 0.01, 0.01};
  const double thrust[4] = {10.0, 33.0, 33.3, 33.0};
  for (int k = 0; k < 4; ++k) {
    ticks[k].time_s = 0.01 * k;
    ticks[k].truth.position_m = Vec3(0, 0, 1);
    ticks[k].reference.position_m = Vec3(0, 0, 1);
    ticks[k].command = AttitudeCommand{roll[k], pitch[k], 0.0, thrust[k]};
  }
  const RunSummary sum = summarize(s, ticks);
  // Window pairs (1,2), (2,3): roll 0.02, -0.04; pitch 0, 0; thrust 0.3, -0.3.
  EXPECT_EQ(sum.command_smoothness.pairs, 2);
  EXPECT_NEAR(sum.command_smoothness.roll_rad, std::sqrt(20e-4 / 2), 1e-12);
  EXPECT_NEAR(sum.command_smoothness.roll_pitch_rad, std::sqrt(20e-4 / 4), 1e-12);
  EXPECT_NEAR(sum.command_smoothness.thrust_n, 0.3, 1e-12);

  RunResult run;
  run.controller = "lmpc";
  run.scenario = s.name;
  run.ticks = ticks;
  run.summary = sum;
  const nlohmann::json j = nlohmann::json::parse(results_json(run));
  EXPECT_NEAR(j["command_smoothness"]["roll_pitch_rad"].get<double>(), std::sqrt(20e-4 / 4), 1e-12);
  EXPECT_NEAR(j["command_smoothness"]["thrust_n"].get<double>(), 0.3, 1e-12);
  EXPECT_TRUE(j.contains("max_tilt_rad"));
}

}  // namespace
}  // namespace mavmpc
