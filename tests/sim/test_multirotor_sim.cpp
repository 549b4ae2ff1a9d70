// Full plant: equilibria, exact solutions, conservation laws, motors, drag, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/model/vehicle_params.hpp"
#include "mavmpc/sim/multirotor_sim.hpp"

namespace mavmpc {
namespace {

VehicleParams quad_x() {
  return load_vehicle_file(MAVMPC_SOURCE_DIR "/config/vehicles/quad_x.yaml");
}

TEST(MultirotorSim, HoverEquilibriumWithInverseAllocationRotorSpeeds) {
  for (const VehicleParams& vehicle : {neo_hexacopter(), quad_x()}) {
    MultirotorSim sim(vehicle);
    VehicleState start;
    start.position_m = Vec3(1.0, -2.0, 3.0);
    start.attitude = quaternion_from_euler({0.0, 0.0, 0.7});
    sim.reset(start);
    const RotorVector hover = sim.hover_rotor_speeds();
    // The hover speeds really are A^+ [m g; 0]: equal for these symmetric frames.
    EXPECT_NEAR(hover.maxCoeff() - hover.minCoeff(), 0.0, 1e-9);
    const double n_expected =
        std::sqrt(vehicle.hover_thrust_n() /
                  (vehicle.thrust_constant * static_cast<double>(vehicle.rotors.size())));
    EXPECT_NEAR(hover(0), n_expected, 1e-9 * n_expected);
    sim.set_rotor_speed_command(hover);
    sim.advance(10.0);
    const VehicleState s = sim.state();
    EXPECT_NEAR(s.time_s, 10.0, 1e-12);
    EXPECT_LT((s.position_m - start.position_m).norm(), 1e-9) << vehicle.name;
    EXPECT_LT(s.velocity_mps.norm(), 1e-9);
    EXPECT_LT(s.body_rate_radps.norm(), 1e-9);
    EXPECT_LT(s.attitude.angularDistance(start.attitude), 1e-9);
  }
}

TEST(MultirotorSim, FreeFallMatchesHalfGTSquared) {
  for (double k_n : {1.269e-5, 5e-4}) {  // thrust constant irrelevant with stopped rotors
    VehicleParams vehicle = neo_hexacopter();
    vehicle.thrust_constant = k_n;
    MultirotorSim sim(vehicle);
    VehicleState start;
    start.position_m = Vec3(0.0, 0.0, 100.0);
    start.velocity_mps = Vec3(1.0, 0.0, 0.0);
    sim.reset(start);
    sim.set_motors_armed(false);
    sim.set_rotor_speeds(RotorVector::Zero(6));
    sim.advance(3.0);
    const VehicleState s = sim.state();
    const double t = 3.0;
    const double drop = 0.5 * kGravity * t * t;
    EXPECT_NEAR(100.0 - s.position_m.z(), drop, 1e-9 * drop);
    EXPECT_NEAR(s.velocity_mps.z(), -kGravity * t, 1e-9 * kGravity * t);
    EXPECT_NEAR(s.position_m.x(), t, 1e-9 * t);
    EXPECT_DOUBLE_EQ(sim.rotor_speeds().maxCoeff(), 0.0);
  }
}

TEST(MultirotorSim, TorqueFreeRotationConservesMomentumAndEnergy) {
  VehicleParams vehicle = neo_hexacopter();
  vehicle.inertia_kgm2 << 0.0609, 0.004, -0.002, 0.004, 0.0688, 0.003, -0.002, 0.003, 0.129;
  MultirotorSim sim(vehicle);
  VehicleState start;
  start.attitude = quaternion_from_euler({0.3, -0.2, 1.0});
  start.body_rate_radps = Vec3(2.0, -1.0, 3.0);  // not about a principal axis
  sim.reset(start);
  sim.set_motors_armed(false);
  sim.set_rotor_speeds(RotorVector::Zero(6));
  const Mat3& j = vehicle.inertia_kgm2;
  auto momentum = [&](const VehicleState& s) {
    return Vec3(s.attitude.toRotationMatrix() * (j * s.body_rate_radps));
  };
  auto energy = [&](const VehicleState& s) {
    return 0.5 * s.body_rate_radps.dot(j * s.body_rate_radps);
  };
  const Vec3 h0 = momentum(sim.state());
  const double e0 = energy(sim.state());
  double max_orth_error = 0.0;
  for (int k = 0; k < 60; ++k) {
    sim.advance(1.0);
    const Mat3 r = sim.state().attitude.toRotationMatrix();
    max_orth_error = std::max(max_orth_error, (r.transpose() * r - Mat3::Identity()).norm());
  }
  const VehicleState s = sim.state();
  EXPECT_LT((momentum(s) - h0).norm(), 1e-8 * h0.norm());
  EXPECT_NEAR(energy(s), e0, 1e-8 * e0);
  EXPECT_LT(max_orth_error, 1e-12);
  // The rate really changed direction (a non-trivial tumble), so the checks above mean something.
  EXPECT_GT((s.body_rate_radps - start.body_rate_radps).norm(), 0.1);
}

TEST(MultirotorSim, AttitudeStaysOrthonormalOverALongControlledRun) {
  const VehicleParams vehicle = neo_hexacopter();
  MultirotorSim sim(vehicle);
  sim.advance(5.0);
  EXPECT_LT(sim.state().position_m.norm(), 1e-9);  // the controller holds the hover equilibrium
  AttitudeCommand cmd;
  cmd.roll_rad = 0.2;
  cmd.pitch_rad = -0.1;
  cmd.yaw_rate_radps = 1.0;
  cmd.thrust_n = vehicle.hover_thrust_n();
  sim.set_command(cmd);
  double max_error = 0.0;
  for (int k = 0; k < 200; ++k) {
    sim.advance(1.0);
    const Quat q = sim.state().attitude;
    const Mat3 r = q.toRotationMatrix();
    max_error = std::max(max_error, (r.transpose() * r - Mat3::Identity()).norm());
    max_error = std::max(max_error, std::abs(q.norm() - 1.0));
  }
  EXPECT_LT(max_error, 1e-12);
  EXPECT_NEAR(sim.state().time_s, 205.0, 1e-9);
  EXPECT_NEAR(sim.state().body_rate_radps.norm(), 1.0, 0.05);
}

TEST(MultirotorSim, MotorsSaturateAtMaxSpeedAndFollowTheirTimeConstant) {
  const VehicleParams vehicle = neo_hexacopter();
  SimSettings settings;
  settings.rate_hz = 5000.0;  // tau_m = 0.0182 s is a whole number of 0.2 ms steps
  MultirotorSim sim(vehicle, settings);
  const RotorVector n0 = sim.hover_rotor_speeds();
  RotorVector target = n0;
  target(0) = 900.0;   // within limits
  target(1) = 5000.0;  // above n_max: clamped
  target(2) = -50.0;   // below idle: clamped to n_min
  sim.set_rotor_speed_command(target);
  sim.advance(vehicle.motor_time_constant_s);
  const double frac = (sim.rotor_speeds()(0) - n0(0)) / (900.0 - n0(0));
  EXPECT_NEAR(frac, 1.0 - std::exp(-1.0), 1e-9);  // 63.2 % after one time constant
  EXPECT_DOUBLE_EQ(sim.rotor_speed_commands()(1), vehicle.rotor_speed_max_radps);
  EXPECT_DOUBLE_EQ(sim.rotor_speed_commands()(2), vehicle.rotor_speed_min_radps);
  double max_seen = 0.0;
  for (int i = 0; i < 2000; ++i) {
    sim.step();
    max_seen = std::max(max_seen, sim.rotor_speeds()(1));
  }
  EXPECT_LE(max_seen, vehicle.rotor_speed_max_radps);
  EXPECT_NEAR(sim.rotor_speeds()(1), vehicle.rotor_speed_max_radps, 1e-6);
  EXPECT_NEAR(sim.rotor_speeds()(2), vehicle.rotor_speed_min_radps, 1e-6);
}

TEST(MultirotorSim, RotorDragInConstantWindHasTheAnalyticSolution) {
  // Level vehicle on hover rotor speeds (f_T = m g, no torque) in an 11 m/s wind: the horizontal
  // air-relative velocity obeys m dv/dt = -f_T k_D (v - w), so v = w (1 - exp(-g k_D t)).
  const VehicleParams vehicle = neo_hexacopter();
  WindSettings wind;
  wind.mean_mps = Vec3(11.0 * std::cos(0.4), 11.0 * std::sin(0.4), 0.0);
  MultirotorSim sim(vehicle, SimSettings{}, wind);
  VehicleState start;
  start.attitude = quaternion_from_euler({0.0, 0.0, 1.3});  // yawed: R^T v_rel is not v_rel
  sim.reset(start);
  sim.set_rotor_speed_command(sim.hover_rotor_speeds());
  const double a = kGravity * vehicle.rotor_drag_coefficient;
  for (double t : {2.0, 10.0, 30.0}) {
    sim.advance(t - sim.time_s());
    const VehicleState s = sim.state();
    const Vec3 v_expected = wind.mean_mps * (1.0 - std::exp(-a * t));
    const Vec3 p_expected = wind.mean_mps * (t - (1.0 - std::exp(-a * t)) / a);
    EXPECT_LT((s.velocity_mps - v_expected).norm(), 1e-9 * 11.0) << t;
    EXPECT_LT((s.position_m - p_expected).norm(), 1e-8 * p_expected.norm()) << t;
    // Drag opposes the air-relative motion.
    EXPECT_LT(sim.rotor_drag_force_n().dot(s.velocity_mps - wind.mean_mps), 0.0);
  }
  // After 30 s (about 3 time constants) the vehicle drifts at nearly the wind speed.
  EXPECT_GT(sim.state().velocity_mps.norm(), 0.94 * 11.0);
}

TEST(MultirotorSim, RotorDragForceUnderTheAttitudeControllerIsFtKdVrel) {
  const VehicleParams vehicle = neo_hexacopter();
  WindSettings wind;
  wind.mean_mps = Vec3(11.0, 0.0, 0.0);
  MultirotorSim sim(vehicle, SimSettings{}, wind);
  AttitudeCommand level;
  level.thrust_n = vehicle.hover_thrust_n();
  sim.set_command(level);
  sim.advance(5.0);
  const double vx0 = sim.state().velocity_mps.x();
  sim.step();
  const double vx1 = sim.state().velocity_mps.x();
  const double accel = (vx1 - vx0) / sim.step_s();
  const double expected = vehicle.hover_thrust_n() * vehicle.rotor_drag_coefficient *
                          (11.0 - 0.5 * (vx0 + vx1)) / vehicle.mass_kg;
  EXPECT_NEAR(accel, expected, 2e-3 * expected);
  EXPECT_NEAR(euler_from_quaternion(sim.state().attitude).roll_rad, 0.0, 1e-6);
  EXPECT_NEAR(sim.rotor_drag_force_n().x(),
              vehicle.hover_thrust_n() * vehicle.rotor_drag_coefficient * (11.0 - vx1),
              2e-3 * expected * vehicle.mass_kg);
}

TEST(MultirotorSim, ExternalForceAccelerates) {
  const VehicleParams vehicle = neo_hexacopter();
  MultirotorSim sim(vehicle);
  sim.set_rotor_speed_command(sim.hover_rotor_speeds());
  sim.set_external_force(Vec3(0.0, 3.42, 0.0));
  sim.advance(2.0);
  // Still air: rotor drag damps the motion, m dv/dt = F - f_T k_D v with f_T = m g.
  const double a = kGravity * vehicle.rotor_drag_coefficient;
  const double v_terminal = 3.42 / (vehicle.hover_thrust_n() * vehicle.rotor_drag_coefficient);
  EXPECT_NEAR(sim.state().velocity_mps.y(), v_terminal * (1.0 - std::exp(-2.0 * a)), 1e-9);
  EXPECT_NEAR(sim.state().position_m.y(), v_terminal * (2.0 - (1.0 - std::exp(-2.0 * a)) / a),
              1e-9);
  EXPECT_NEAR(sim.state().position_m.z(), 0.0, 1e-9);
}

TEST(MultirotorSim, LostRotorCreatesTheExpectedTorqueAndThrustDeficit) {
  const VehicleParams vehicle = neo_hexacopter();
  MultirotorSim sim(vehicle);
  sim.set_rotor_speed_command(sim.hover_rotor_speeds());
  sim.set_rotor_efficiency(0, 0.0);  // rotor 1 at +30 deg: front left
  sim.step();
  const VehicleState s = sim.state();
  const double dt = sim.step_s();
  EXPECT_NEAR(s.velocity_mps.z() / dt, -kGravity / 6.0, 1e-3);
  EXPECT_LT(s.body_rate_radps.x(), 0.0);  // the left side drops
  EXPECT_GT(s.body_rate_radps.y(), 0.0);  // the nose drops (positive pitch, z up)
  sim.set_rotor_efficiency(0, 1.0);
  sim.reset(VehicleState{});
  sim.set_rotor_speed_command(sim.hover_rotor_speeds());
  sim.advance(1.0);
  EXPECT_LT(sim.state().position_m.norm(), 1e-9);
}

TEST(MultirotorSim, DeterministicBySeed) {
  const VehicleParams vehicle = neo_hexacopter();
  WindSettings wind;
  wind.mean_mps = Vec3(5.0, -2.0, 0.0);
  wind.turbulence_intensity_mps = 1.5;
  wind.gusts.push_back({1.0, 0.5, Vec3(0.0, 4.0, 0.0)});
  auto run = [&](std::uint64_t seed) {
    MultirotorSim sim(vehicle, SimSettings{}, wind, seed);
    AttitudeCommand cmd;
    cmd.roll_rad = 0.1;
    cmd.yaw_rate_radps = 0.3;
    cmd.thrust_n = vehicle.hover_thrust_n();
    sim.set_command(cmd);
    std::vector<double> log;
    for (int i = 0; i < 3000; ++i) {
      sim.step();
      const VehicleState s = sim.state();
      log.insert(log.end(),
                 {s.position_m.x(), s.position_m.y(), s.position_m.z(), s.velocity_mps.x(),
                  s.attitude.w(), s.attitude.x(), s.body_rate_radps.z(), sim.wind_velocity().x()});
    }
    return log;
  };
  const std::vector<double> a = run(7), b = run(7), c = run(8);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_TRUE(a == b);  // bit-identical
  EXPECT_FALSE(a == c);
  double diff = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) diff = std::max(diff, std::abs(a[i] - c[i]));
  EXPECT_GT(diff, 1e-3);
}

TEST(MultirotorSim, ResetRestartsTheSameTrajectory) {
  const VehicleParams vehicle = neo_hexacopter();
  WindSettings wind;
  wind.turbulence_intensity_mps = 1.0;
  MultirotorSim sim(vehicle, SimSettings{}, wind, 3);
  sim.advance(1.0);
  const VehicleState first = sim.state();
  sim.reset(VehicleState{});
  sim.advance(1.0);
  const VehicleState second = sim.state();
  EXPECT_EQ(first.position_m, second.position_m);
  EXPECT_EQ(first.attitude.coeffs(), second.attitude.coeffs());
}

TEST(MultirotorSim, RejectsAttitudeRateThatDoesNotDivideTheSimRate) {
  VehicleParams vehicle = neo_hexacopter();
  vehicle.attitude_controller.rate_hz = 300.0;
  try {
    MultirotorSim sim(vehicle);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("attitude_controller.rate_hz"), std::string::npos);
  }
  vehicle.attitude_controller.rate_hz = 250.0;
  EXPECT_NO_THROW(MultirotorSim sim(vehicle));
  SimSettings bad;
  bad.rate_hz = 0.0;
  EXPECT_THROW(MultirotorSim sim(neo_hexacopter(), bad), ConfigError);
}

}  // namespace
}  // namespace mavmpc
