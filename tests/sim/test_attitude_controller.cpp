// Low-level attitude controller: step responses against Table 2, saturation handling, limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/model/vehicle_params.hpp"
#include "mavmpc/sim/attitude_controller.hpp"
#include "mavmpc/sim/multirotor_sim.hpp"
#include "sim/step_fit.hpp"

namespace mavmpc {
namespace {

VehicleParams quad_x() {
  return load_vehicle_file(MAVMPC_SOURCE_DIR "/config/vehicles/quad_x.yaml");
}

// Simulates a step of roll (axis 0) or pitch (axis 1) and fits a first-order model.
test::FirstOrderFit fit_step(const VehicleParams& vehicle, int axis, double step_rad,
                             double duration_s = 1.5) {
  MultirotorSim sim(vehicle);
  sim.reset(VehicleState{});
  AttitudeCommand cmd;
  cmd.thrust_n = vehicle.hover_thrust_n();
  (axis == 0 ? cmd.roll_rad : cmd.pitch_rad) = step_rad;
  sim.set_command(cmd);
  std::vector<double> t, y;
  const long n = static_cast<long>(duration_s / sim.step_s() + 0.5);
  for (long i = 0; i < n; ++i) {
    sim.step();
    const EulerAngles e = euler_from_quaternion(sim.state().attitude);
    t.push_back(sim.time_s());
    y.push_back(axis == 0 ? e.roll_rad : e.pitch_rad);
  }
  return test::fit_first_order(t, y, step_rad);
}

TEST(AttitudeController, NeoRollAndPitchStepsMatchTable2) {
  const VehicleParams neo = neo_hexacopter();
  for (double step_deg : {5.0, 10.0}) {
    const double step = step_deg * kPi / 180.0;
    const test::FirstOrderFit roll = fit_step(neo, 0, step);
    const test::FirstOrderFit pitch = fit_step(neo, 1, step);
    std::printf("NEO %.0f deg: roll tau %.4f k %.4f rms %.2e | pitch tau %.4f k %.4f rms %.2e\n",
                step_deg, roll.tau_s, roll.gain, roll.rms_error, pitch.tau_s, pitch.gain,
                pitch.rms_error);
    EXPECT_NEAR(roll.tau_s, 0.1901, 0.1 * 0.1901);
    EXPECT_NEAR(roll.gain, 0.91, 0.1 * 0.91);
    EXPECT_NEAR(pitch.tau_s, 0.1721, 0.1 * 0.1721);
    EXPECT_NEAR(pitch.gain, 0.96, 0.1 * 0.96);
    // The response really is close to first order (a fit to an oscillation would not be).
    EXPECT_LT(roll.rms_error, 0.05 * step);
    EXPECT_LT(pitch.rms_error, 0.05 * step);
  }
}

TEST(AttitudeController, QuadXStepsMatchItsAttitudeModel) {
  const VehicleParams quad = quad_x();
  const double step = 8.0 * kPi / 180.0;
  const test::FirstOrderFit roll = fit_step(quad, 0, step);
  const test::FirstOrderFit pitch = fit_step(quad, 1, step);
  std::printf("quad_x: roll tau %.4f k %.4f | pitch tau %.4f k %.4f\n", roll.tau_s, roll.gain,
              pitch.tau_s, pitch.gain);
  EXPECT_NEAR(roll.tau_s, quad.attitude_model.roll_time_constant_s, 0.1 * 0.12);
  EXPECT_NEAR(roll.gain, quad.attitude_model.roll_gain, 0.1);
  EXPECT_NEAR(pitch.tau_s, quad.attitude_model.pitch_time_constant_s, 0.1 * 0.12);
  EXPECT_NEAR(pitch.gain, quad.attitude_model.pitch_gain, 0.1);
}

TEST(AttitudeController, RollStepSettlesAtTheScaledCommand) {
  const VehicleParams neo = neo_hexacopter();
  MultirotorSim sim(neo);
  AttitudeCommand cmd;
  cmd.roll_rad = 10.0 * kPi / 180.0;
  cmd.thrust_n = neo.hover_thrust_n() / std::cos(cmd.roll_rad);
  sim.set_command(cmd);
  double peak = 0.0;
  for (int i = 0; i < 2000; ++i) {
    sim.step();
    peak = std::max(peak, euler_from_quaternion(sim.state().attitude).roll_rad);
  }
  const EulerAngles e = euler_from_quaternion(sim.state().attitude);
  const double target = neo.attitude_controller.roll_command_scale * cmd.roll_rad;
  EXPECT_NEAR(e.roll_rad, target, 1e-4);
  EXPECT_NEAR(e.pitch_rad, 0.0, 1e-4);
  EXPECT_LT(sim.state().body_rate_radps.norm(), 1e-3);
  EXPECT_LT(peak, 1.05 * target);  // close to first order: little overshoot
  // Thrust compensated for the tilt: altitude holds while the vehicle accelerates sideways.
  EXPECT_LT(std::abs(sim.state().velocity_mps.z()), 0.3);
  EXPECT_LT(sim.state().velocity_mps.y(), -1.0);  // positive roll tilts thrust towards -y
}

TEST(AttitudeController, TracksYawRate) {
  const VehicleParams neo = neo_hexacopter();
  MultirotorSim sim(neo);
  AttitudeCommand cmd;
  cmd.yaw_rate_radps = 0.5;
  cmd.thrust_n = neo.hover_thrust_n();
  sim.set_command(cmd);
  sim.advance(2.0);
  EXPECT_NEAR(sim.state().body_rate_radps.z(), 0.5, 1e-3);
  const double yaw0 = euler_from_quaternion(sim.state().attitude).yaw_rad;
  sim.advance(1.0);
  const double yaw1 = euler_from_quaternion(sim.state().attitude).yaw_rad;
  EXPECT_NEAR(wrap_angle(yaw1 - yaw0), 0.5, 1e-3);
  // No altitude loop: the thrust dip of the yaw transient (motor lag in n, not n^2) leaves a
  // small sink rate, but no horizontal drift.
  EXPECT_LT(sim.state().position_m.head<2>().norm(), 1e-9);
  EXPECT_LT(sim.state().position_m.norm(), 0.3) << sim.state().position_m.transpose();
  EXPECT_LT(sim.state().velocity_mps.norm(), 0.1) << sim.state().velocity_mps.transpose();
}

TEST(AttitudeController, SaturationKeepsThrustAndTiltTorqueBeforeYaw) {
  const VehicleParams neo = neo_hexacopter();
  const AttitudeController controller(neo);
  const Allocation& a = controller.allocation();
  const double n_min = neo.rotor_speed_min_radps, n_max = neo.rotor_speed_max_radps;
  RotorVector n;
  // Inside the limits: no saturation, exact allocation.
  const Wrench w(35.0, 0.3, -0.2, 0.05);
  EXPECT_FALSE(controller.allocate(w, &n));
  EXPECT_LT((a.wrench(n.cwiseAbs2()) - w).norm(), 1e-9);
  // A yaw torque too big for the rotors is reduced; thrust and roll/pitch torque are kept.
  const Wrench yaw_heavy(35.0, 0.3, -0.2, 5.0);
  EXPECT_TRUE(controller.allocate(yaw_heavy, &n));
  Wrench got = a.wrench(n.cwiseAbs2());
  EXPECT_NEAR(got(0), 35.0, 1e-9);
  EXPECT_NEAR(got(1), 0.3, 1e-9);
  EXPECT_NEAR(got(2), -0.2, 1e-9);
  EXPECT_GT(got(3), 0.1);  // as much yaw as fits, same sign
  EXPECT_LT(got(3), 5.0);
  EXPECT_LE(n.maxCoeff(), n_max + 1e-9);
  EXPECT_GE(n.minCoeff(), n_min - 1e-9);
  // Roll torque that does not fit at this thrust: thrust shifts, roll torque is kept.
  const Wrench low_thrust(2.0, 2.0, 0.0, 0.0);
  EXPECT_TRUE(controller.allocate(low_thrust, &n));
  got = a.wrench(n.cwiseAbs2());
  EXPECT_NEAR(got(1), 2.0, 1e-9);
  EXPECT_GT(got(0), 2.0);
  // Roll torque beyond what the rotors can give at all: scaled down, inside the limits.
  const Wrench huge(35.0, 50.0, 0.0, 1.0);
  EXPECT_TRUE(controller.allocate(huge, &n));
  got = a.wrench(n.cwiseAbs2());
  EXPECT_GT(got(1), 1.0);
  EXPECT_LE(n.maxCoeff(), n_max + 1e-9);
  EXPECT_GE(n.minCoeff(), n_min - 1e-9);
  EXPECT_NEAR(got(2), 0.0, 1e-6);
}

TEST(AttitudeController, ThrustCommandIsClampedAndSaturationReported) {
  const VehicleParams neo = neo_hexacopter();
  MultirotorSim sim(neo);
  AttitudeCommand cmd;
  cmd.thrust_n = 1000.0;
  sim.set_command(cmd);
  sim.advance(0.5);
  EXPECT_NEAR(sim.rotor_speed_commands().minCoeff(), neo.rotor_speed_max_radps, 1e-6);
  EXPECT_GT(sim.state().velocity_mps.z(), 0.0);
  cmd.thrust_n = -5.0;  // below zero: idle speed, falls
  sim.set_command(cmd);
  sim.advance(0.5);
  EXPECT_NEAR(sim.rotor_speed_commands().maxCoeff(), neo.rotor_speed_min_radps, 1e-6);
  EXPECT_TRUE(sim.attitude_controller_saturated());
}

TEST(AttitudeController, NonFiniteCommandFallsBackToLevelHover) {
  const VehicleParams neo = neo_hexacopter();
  MultirotorSim sim(neo);
  AttitudeCommand cmd;
  cmd.roll_rad = std::nan("");
  cmd.thrust_n = neo.hover_thrust_n();
  sim.set_command(cmd);
  sim.advance(1.0);
  const VehicleState s = sim.state();
  EXPECT_TRUE(is_finite(s));
  EXPECT_LT(s.position_m.norm(), 1e-6);
}

}  // namespace
}  // namespace mavmpc
