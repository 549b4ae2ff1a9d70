// Loss of a rotor: the autopilot's allocation re-solved over the remaining rotors with thrust,
// roll and pitch ahead of yaw keeps a hexacopter up.
#include <gtest/gtest.h>

#include <cmath>

#include "mavmpc/model/vehicle_params.hpp"
#include "mavmpc/sim/attitude_controller.hpp"
#include "mavmpc/sim/multirotor_sim.hpp"

namespace mavmpc {
namespace {

double tilt_deg(const VehicleState& s) {
  const Vec3 z = s.attitude * Vec3::UnitZ();
  return std::acos(std::clamp(z.z(), -1.0, 1.0)) * 180.0 / kPi;
}

TEST(RotorFailure, DegradedAllocationGivesThrustRollAndPitchExactlyAndIdlesTheLostRotor) {
  const VehicleParams v = neo_hexacopter();
  AttitudeController c(v);
  ASSERT_TRUE(c.set_rotor_lost(0, true));
  EXPECT_TRUE(c.degraded());
  const double idle_sq = v.rotor_speed_min_radps * v.rotor_speed_min_radps;
  for (const Wrench& w : {Wrench(v.hover_thrust_n(), 0, 0, 0), Wrench(36.0, 0.3, -0.2, 0.0),
                          Wrench(30.0, -0.4, 0.4, 0.05)}) {
    RotorVector n;
    c.allocate(w, &n);
    ASSERT_EQ(n.size(), 6);
    EXPECT_NEAR(n(0), v.rotor_speed_min_radps, 1e-9);  // the lost rotor idles
    RotorVector n_sq = n.cwiseAbs2();
    n_sq(0) = 0.0;  // it gives nothing
    const Wrench got = c.allocation().matrix() * n_sq;
    EXPECT_NEAR(got(0), w(0), 1e-6 * w(0)) << w.transpose();
    EXPECT_NEAR(got(1), w(1), 1e-6) << w.transpose();
    EXPECT_NEAR(got(2), w(2), 1e-6) << w.transpose();
    // Yaw is what is left: with rotor 0 lost the opposite rotor 3 must idle for zero yaw
    // torque at zero roll/pitch torque, so only part of the yaw demand can be met.
    EXPECT_TRUE((n.array().square() >= idle_sq - 1e-6).all());
  }
  ASSERT_TRUE(c.set_rotor_lost(0, false));
  EXPECT_FALSE(c.degraded());
  EXPECT_FALSE(c.set_rotor_lost(6, true));
  EXPECT_FALSE(c.set_rotor_lost(-1, true));
}

// A quadrotor on three rotors has no yaw authority, and zero roll/pitch torque needs the rotor
// opposite the lost one at zero thrust: the allocation can only stay inside the rotor limits
// (flying on would need the spinning strategy of Mueller & D'Andrea, which is not modelled).
TEST(RotorFailure, QuadrotorAllocationStaysInsideTheRotorLimits) {
  VehicleParams v = neo_hexacopter();
  v.layout = FrameLayout::kQuadX;
  v.rotors = rotors_for_layout(v.layout, v.arm_length_m);
  AttitudeController c(v);
  ASSERT_TRUE(c.set_rotor_lost(1, true));
  RotorVector n;
  c.allocate(Wrench(25.0, 0.1, 0.1, 0.05), &n);
  ASSERT_EQ(n.size(), 4);
  EXPECT_NEAR(n(1), v.rotor_speed_min_radps, 1e-9);
  EXPECT_TRUE((n.array() >= v.rotor_speed_min_radps - 1e-9).all());
  EXPECT_TRUE((n.array() <= v.rotor_speed_max_radps + 1e-9).all());
}

TEST(RotorFailure, HexacopterHoversOnFiveRotors) {
  const VehicleParams v = neo_hexacopter();
  MultirotorSim sim(v);
  VehicleState start;
  start.position_m = Vec3(0, 0, 2);
  sim.reset(start);
  sim.set_command(AttitudeCommand{0, 0, 0, v.hover_thrust_n()});
  sim.advance(0.5);
  ASSERT_TRUE(sim.fail_rotor(0));
  double worst_tilt = 0.0;
  for (int i = 0; i < 30; ++i) {
    sim.advance(0.1);
    worst_tilt = std::max(worst_tilt, tilt_deg(sim.state()));
  }
  EXPECT_LT(worst_tilt, 3.0);
  // The attitude loop holds it level; the thrust is the commanded one, so it barely sinks.
  EXPECT_LT(std::abs(sim.state().velocity_mps.z()), 0.2);
  EXPECT_LT(std::abs(sim.state().position_m.z() - 2.0), 0.5);
  EXPECT_FALSE(sim.fail_rotor(9));
}

}  // namespace
}  // namespace mavmpc
