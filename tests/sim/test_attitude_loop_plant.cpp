// Reduced plant (eq. 3a, 3b, 5 behind the Plant interface) against its model and the full plant.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mavmpc/model/vehicle_params.hpp"
#include "mavmpc/sim/attitude_loop_plant.hpp"
#include "mavmpc/sim/multirotor_sim.hpp"

namespace mavmpc {
namespace {

TEST(AttitudeLoopPlant, HoversAndFollowsTheFirstOrderRollModelExactly) {
  const VehicleParams neo = neo_hexacopter();
  AttitudeLoopPlant plant(neo);
  plant.advance(2.0);
  EXPECT_LT(plant.state().position_m.norm(), 1e-12);
  AttitudeCommand cmd;
  cmd.roll_rad = 0.1;
  cmd.thrust_n = neo.hover_thrust_n();
  plant.set_command(cmd);
  plant.advance(0.3);
  const double t = 0.3;
  const double expected = 0.91 * 0.1 * (1.0 - std::exp(-t / 0.1901));
  const EulerAngles e = euler_from_quaternion(plant.state().attitude);
  EXPECT_NEAR(e.roll_rad, expected, 1e-10);
  // Body rates from the Euler rates of eq. (5a).
  EXPECT_NEAR(plant.state().body_rate_radps.x(), (0.091 - e.roll_rad) / 0.1901, 1e-9);
  EXPECT_NEAR(plant.state().time_s, 2.3, 1e-12);
}

TEST(AttitudeLoopPlant, MatchesTheFullPlantForASmallStep) {
  const VehicleParams neo = neo_hexacopter();
  AttitudeLoopPlant reduced(neo);
  MultirotorSim full(neo);
  AttitudeCommand cmd;
  cmd.roll_rad = 0.08;
  cmd.pitch_rad = -0.05;
  cmd.yaw_rate_radps = 0.2;
  cmd.thrust_n = neo.hover_thrust_n() / (std::cos(0.073) * std::cos(0.048));
  reduced.set_command(cmd);
  full.set_command(cmd);
  double max_roll_err = 0.0, max_pitch_err = 0.0;
  for (int i = 0; i < 1500; ++i) {
    reduced.step();
    full.step();
    const EulerAngles a = euler_from_quaternion(reduced.state().attitude);
    const EulerAngles b = euler_from_quaternion(full.state().attitude);
    max_roll_err = std::max(max_roll_err, std::abs(a.roll_rad - b.roll_rad));
    max_pitch_err = std::max(max_pitch_err, std::abs(a.pitch_rad - b.pitch_rad));
  }
  // The full loop is of higher order (rate loop, motor lag): the largest gap is early in the
  // transient; once settled both sit at k * command.
  EXPECT_LT(max_roll_err, 0.15 * 0.08);
  EXPECT_LT(max_pitch_err, 0.15 * 0.05);
  const VehicleState r = reduced.state(), f = full.state();
  const EulerAngles er = euler_from_quaternion(r.attitude), ef = euler_from_quaternion(f.attitude);
  EXPECT_NEAR(er.roll_rad, ef.roll_rad, 0.02 * 0.08);
  EXPECT_NEAR(er.pitch_rad, ef.pitch_rad, 0.02 * 0.05);
  EXPECT_NEAR(er.yaw_rad, 0.3, 1e-9);
  EXPECT_NEAR(ef.yaw_rad, 0.3, 0.03);  // the rate loop's lag of about 1 / rate_p_yaw
  // Translation driven by the tilt: within 10 % after 1.5 s.
  EXPECT_LT((r.position_m - f.position_m).norm(), 0.1 * f.position_m.norm());
  EXPECT_GT(f.position_m.head<2>().norm(), 0.2);
}

TEST(AttitudeLoopPlant, WindDragAndExternalForce) {
  const VehicleParams neo = neo_hexacopter();
  WindSettings wind;
  wind.mean_mps = Vec3(11.0, 0.0, 0.0);
  AttitudeLoopPlant plant(neo, SimSettings{}, wind);
  plant.advance(10.0);
  const double a = kGravity * neo.rotor_drag_coefficient;
  EXPECT_NEAR(plant.state().velocity_mps.x(), 11.0 * (1.0 - std::exp(-10.0 * a)), 1e-9);
  AttitudeLoopPlant pushed(neo);
  pushed.set_external_force(Vec3(0.0, 0.0, neo.mass_kg));  // +1 m/s^2 up
  pushed.advance(1.0);
  EXPECT_NEAR(pushed.state().position_m.z(), 0.5, 1e-9);
}

TEST(AttitudeLoopPlant, ResetAndNonFiniteCommands) {
  const VehicleParams neo = neo_hexacopter();
  AttitudeLoopPlant plant(neo);
  VehicleState start;
  start.time_s = 4.0;
  start.position_m = Vec3(1, 2, 3);
  start.attitude = quaternion_from_euler({0.1, -0.05, 0.4});
  plant.reset(start);
  EXPECT_LT(plant.state().attitude.angularDistance(start.attitude), 1e-12);
  AttitudeCommand bad;
  bad.thrust_n = std::nan("");
  plant.set_command(bad);  // ignored
  plant.advance(0.5);
  EXPECT_TRUE(is_finite(plant.state()));
  EXPECT_NEAR(plant.time_s(), 4.5, 1e-12);
}

}  // namespace
}  // namespace mavmpc
