// Offset-free hover on odometry with a velocity bias (an estimator whose velocity disagrees
// with its own position by 2 cm/s, as ArduPilot's EKF does by 1.5-3 cm/s): with the observer's
// velocity-bias state every controller holds the reference; without it (the paper's filter)
// the MPCs hold 2.3-2.5 cm and the PID 1.7 cm (docs/simulator.md, "Velocity bias").
#include <gtest/gtest.h>

#include <string>

#include "mavmpc/experiment/closed_loop.hpp"
#include "mavmpc/experiment/controller_factory.hpp"
#include "mavmpc/experiment/scenario.hpp"

namespace mavmpc {
namespace {

Scenario biased_hover(const std::string& observer) {
  return parse_scenario_yaml(
      "vehicle: ../vehicles/neo.yaml\nduration_s: 12\nseed: 1\n"
      "trajectory: {type: hover, position_m: [0, 0, 1]}\n"
      "sensor: {velocity_bias_mps: [0.02, -0.02, 0.0]}\n" +
          observer,
      "biased_hover.yaml", std::string(MAVMPC_SOURCE_DIR) + "/config/scenarios/");
}

struct Hold {
  Vec3 mean_error_m = Vec3::Zero();             // true position minus reference
  Vec3 mean_velocity_error_mps = Vec3::Zero();  // controllers' velocity minus the truth
};

// Means over the last 4 s (the first 8 s hold the start-up transient).
Hold hold_of(const Scenario& s, const std::string& controller) {
  auto c = make_controller(controller, s);
  const RunResult r = run_closed_loop(s, *c);
  EXPECT_FALSE(r.summary.crashed) << controller;
  Hold h;
  int n = 0;
  for (const TickRecord& t : r.ticks) {
    if (t.time_s < 8.0) continue;
    h.mean_error_m += t.truth.position_m - t.reference.position_m;
    h.mean_velocity_error_mps += t.estimate.velocity_mps - t.truth.velocity_mps;
    ++n;
  }
  EXPECT_GT(n, 300);
  h.mean_error_m /= n;
  h.mean_velocity_error_mps /= n;
  return h;
}

// 0.5 cm: an eighth of today's MPC offset, three times the unbiased hover's RMSE (1.7 mm).
constexpr double kOffsetBoundM = 0.005;

TEST(OffsetFreeHover, EveryControllerHoldsTheReferenceOnABiasedVelocity) {
  const Scenario s = biased_hover("");
  for (const char* c : {"lmpc", "nmpc", "pid"}) {
    const Hold h = hold_of(s, c);
    EXPECT_LT(h.mean_error_m.head<2>().cwiseAbs().maxCoeff(), kOffsetBoundM)
        << c << ": " << h.mean_error_m.transpose();
    EXPECT_LT(std::abs(h.mean_error_m.z()), kOffsetBoundM) << c;
    // The controllers get the odometry's velocity with the estimated bias removed.
    EXPECT_LT(h.mean_velocity_error_mps.norm(), 0.003)
        << c << ": " << h.mean_velocity_error_mps.transpose();
  }
}

TEST(OffsetFreeHover, WithoutTheBiasStateTheMpcsHoldAnOffset) {
  // The paper's filter reads the bias as a force; the MPCs settle where position and velocity
  // error balance it (2.3 cm on x, -2.5 cm on y).
  const Scenario s = biased_hover("observer: {estimate_velocity_bias: false}\n");
  for (const char* c : {"lmpc", "nmpc"}) {
    const Hold h = hold_of(s, c);
    EXPECT_GT(h.mean_error_m.x(), 0.015) << c;
    EXPECT_LT(h.mean_error_m.y(), -0.015) << c;
  }
}

}  // namespace
}  // namespace mavmpc
