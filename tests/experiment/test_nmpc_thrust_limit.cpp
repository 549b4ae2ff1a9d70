// The NMPC at the thrust limit. The NEO at 4.05 kg hovers at 98.6 % of
// T_max; on the paper's 2 m step in x the thrust bound is active for seconds. With the plain
// Gauss-Newton Hessian the roll and pitch commands flipped between about +0.15 and -0.15 rad every
// tick and the vehicle sank 3.6 m; with the tilt curvature (src/control/nmpc.cpp,
// tilt_curvature) the commands are smooth and the height holds. About 2 s.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "mavmpc/experiment/closed_loop.hpp"
#include "mavmpc/experiment/controller_factory.hpp"
#include "mavmpc/experiment/scenario.hpp"

namespace mavmpc {
namespace {

const std::string kScenarios = std::string(MAVMPC_SOURCE_DIR) + "/config/scenarios/";

TEST(NmpcAtThrustLimit, HeavyNeoStepDoesNotChatterOrSink) {
  Scenario s = load_scenario_file(kScenarios + "step_x.yaml");
  s.vehicle.mass_kg = 4.05;
  s.validate();
  ASSERT_GT(s.vehicle.hover_thrust_n() / s.vehicle.limits.thrust_max_n, 0.985);
  const std::unique_ptr<Controller> nmpc = make_controller("nmpc", s);
  const RunResult r = run_closed_loop(s, *nmpc);
  ASSERT_FALSE(r.summary.crashed) << r.summary.crash_reason;
  ASSERT_EQ(r.ticks.size(), 1200u);

  // The thrust bound is active for a good part of the step (else this tests nothing).
  int at_limit = 0;
  double max_step_rad = 0.0;
  double sum_step_rad = 0.0;
  int reversals = 0;  // a command step of more than 0.05 rad undone by the next tick
  double lowest_z = 1.0;
  for (std::size_t i = 1; i + 1 < r.ticks.size(); ++i) {
    const TickRecord& t = r.ticks[i];
    if (t.time_s < 2.0) continue;
    at_limit += t.command.thrust_n > s.vehicle.limits.thrust_max_n - 1e-6 ? 1 : 0;
    const double d0 = t.command.roll_rad - r.ticks[i - 1].command.roll_rad;
    const double d1 = r.ticks[i + 1].command.roll_rad - t.command.roll_rad;
    max_step_rad = std::max(max_step_rad, std::abs(d1));
    sum_step_rad += std::abs(d1);
    if (std::abs(d0) > 0.05 && std::abs(d1) > 0.05 && d0 * d1 < 0.0) ++reversals;
    lowest_z = std::min(lowest_z, t.truth.position_m.z());
  }
  EXPECT_GT(at_limit, 100);
  // The roll command has nothing to do on an x step: before the fix it moved 0.3 rad per tick.
  EXPECT_EQ(reversals, 0);
  EXPECT_LT(max_step_rad, 0.1);
  EXPECT_LT(sum_step_rad / 1000.0, 0.03);
  // It holds its height (before: z = -2.58 m) and reaches the set point.
  EXPECT_GT(lowest_z, 0.7);
  EXPECT_NEAR(r.ticks.back().truth.position_m.x(), 2.0, 0.05);
  EXPECT_NEAR(r.ticks.back().truth.position_m.z(), 1.0, 0.05);
  ASSERT_TRUE(r.summary.step.has_value());
  EXPECT_LT(r.summary.step->settling_time_s, 5.0);
}

}  // namespace
}  // namespace mavmpc
