// Ground contact and the attitude-loop delay of MultirotorSim: a vehicle rests, slides to the
// Coulomb stopping distance, falls onto the ground at the free-fall speed without bouncing (no
// energy gain), is classed crash or landing by its touchdown speed and tilt, takes off only when
// the thrust exceeds its weight; a delayed plant is the undelayed one shifted by the delay.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mavmpc/sim/multirotor_sim.hpp"
#include "support/allocation_counter.hpp"

namespace mavmpc {
namespace {

SimSettings with_ground(double height_m = 0.0) {
  SimSettings s;
  s.ground.enabled = true;
  s.ground.height_m = height_m;
  return s;
}

double energy_per_kg(const VehicleState& s) {
  return 0.5 * s.velocity_mps.squaredNorm() + kGravity * s.position_m.z();
}

double tilt(const VehicleState& s) {
  return std::acos(std::clamp((s.attitude * Vec3::UnitZ()).z(), -1.0, 1.0));
}

TEST(GroundContact, IdleVehicleRestsLevelOnTheGround) {
  MultirotorSim sim(neo_hexacopter(), with_ground(0.3));
  VehicleState start;
  start.position_m = Vec3(1.0, 2.0, 5.0);  // z is replaced by the ground height
  start.attitude = quaternion_from_euler({0.0, 0.0, 0.7});
  sim.reset_on_ground(start);
  EXPECT_TRUE(sim.ground_contact().in_contact);
  for (int i = 0; i < 3000; ++i) sim.step();
  const VehicleState s = sim.state();
  EXPECT_DOUBLE_EQ(s.position_m.z(), 0.3);
  EXPECT_NEAR(s.position_m.x(), 1.0, 1e-12);
  EXPECT_NEAR(s.velocity_mps.norm(), 0.0, 1e-12);
  EXPECT_NEAR(tilt(s), 0.0, 1e-12);
  EXPECT_NEAR(euler_from_quaternion(s.attitude).yaw_rad, 0.7, 1e-12);
  // Rotors idle until a command asks for thrust.
  for (Eigen::Index i = 0; i < sim.rotor_speeds().size(); ++i) {
    EXPECT_NEAR(sim.rotor_speeds()(i), neo_hexacopter().rotor_speed_min_radps, 1e-9);
  }
  EXPECT_EQ(sim.ground_contact().touchdowns, 0);
  EXPECT_FALSE(sim.ground_contact().crashed);
}

TEST(GroundContact, FallOntoTheGroundHitsAtFreeFallSpeedAndDoesNotBounce) {
  for (const double h : {1.0, 0.1}) {
    MultirotorSim sim(neo_hexacopter(), with_ground());
    VehicleState start;
    start.position_m = Vec3(0.0, 0.0, h);
    sim.reset(start);
    sim.set_motors_armed(false);
    sim.set_rotor_speeds(RotorVector::Zero(6));
    const double e0 = energy_per_kg(sim.state());
    for (int i = 0; i < 2000; ++i) {
      sim.step();
      ASSERT_LE(energy_per_kg(sim.state()), e0 + 1e-9) << "energy gained at step " << i;
    }
    const GroundContactState g = sim.ground_contact();
    ASSERT_EQ(g.touchdowns, 1);  // no bounce: one touchdown, then at rest
    // Free fall from h: sqrt(2 g h) (rotor speeds decay from zero: no thrust at all).
    EXPECT_NEAR(g.last_touchdown_speed_mps, std::sqrt(2.0 * kGravity * h), 0.01);
    EXPECT_NEAR(g.last_touchdown_time_s, std::sqrt(2.0 * h / kGravity), 0.002);
    EXPECT_EQ(g.crashed, h > 0.5) << "h = " << h;  // 4.4 m/s > 2 m/s limit, 1.4 m/s < it
    EXPECT_DOUBLE_EQ(sim.state().position_m.z(), 0.0);
    EXPECT_DOUBLE_EQ(sim.state().velocity_mps.z(), 0.0);
  }
}

TEST(GroundContact, TouchdownTiltBeyondTheLimitIsACrash) {
  MultirotorSim sim(neo_hexacopter(), with_ground());
  VehicleState start;
  start.position_m = Vec3(0.0, 0.0, 0.02);
  start.attitude = quaternion_from_euler({0.7, 0.0, 0.0});  // 40 deg > 30 deg
  sim.reset(start);
  sim.set_motors_armed(false);
  sim.set_rotor_speeds(RotorVector::Zero(6));
  for (int i = 0; i < 200; ++i) sim.step();
  const GroundContactState g = sim.ground_contact();
  ASSERT_EQ(g.touchdowns, 1);
  EXPECT_LT(g.last_touchdown_speed_mps, 1.0);
  EXPECT_NEAR(g.last_touchdown_tilt_rad, 0.7, 0.05);
  EXPECT_TRUE(g.crashed);
  EXPECT_NEAR(tilt(sim.state()), 0.0, 1e-12);  // then held level by the gear
}

TEST(GroundContact, SlideStopsAtTheCoulombDistance) {
  const VehicleParams neo = neo_hexacopter();
  SimSettings settings = with_ground();
  settings.ground.friction = 0.5;
  MultirotorSim sim(neo, settings);
  VehicleState start;
  start.velocity_mps = Vec3(1.0, 0.0, 0.0);
  sim.reset(start);
  sim.set_command(AttitudeCommand{});  // zero thrust: rotors at idle
  sim.set_rotor_speeds(RotorVector::Constant(6, neo.rotor_speed_min_radps));
  for (int i = 0; i < 3000; ++i) sim.step();
  // Normal force per kg: g minus the idle thrust; stopping distance v^2 / (2 mu n).
  const double idle_thrust = 6.0 * neo.thrust_constant * std::pow(neo.rotor_speed_min_radps, 2);
  const double n = kGravity - idle_thrust / neo.mass_kg;
  EXPECT_NEAR(sim.state().position_m.x(), 1.0 / (2.0 * 0.5 * n), 0.002);
  EXPECT_DOUBLE_EQ(sim.state().velocity_mps.x(), 0.0);
}

TEST(GroundContact, TakesOffOnlyWhenTheThrustExceedsTheWeight) {
  const VehicleParams neo = neo_hexacopter();
  MultirotorSim sim(neo, with_ground());
  sim.reset_on_ground(VehicleState{});
  sim.set_command(AttitudeCommand{0.0, 0.0, 0.0, 0.95 * neo.hover_thrust_n()});
  for (int i = 0; i < 1000; ++i) sim.step();
  EXPECT_DOUBLE_EQ(sim.state().position_m.z(), 0.0);
  EXPECT_TRUE(sim.ground_contact().in_contact);
  sim.set_command(AttitudeCommand{0.0, 0.0, 0.0, 1.1 * neo.hover_thrust_n()});
  for (int i = 0; i < 1000; ++i) sim.step();
  // Airborne with about 0.1 g upwards (less the motors' spin-up and the rotor drag): 1 s gives
  // about 0.49 m.
  EXPECT_GT(sim.state().position_m.z(), 0.35);
  EXPECT_LT(sim.state().position_m.z(), 0.5);
  EXPECT_FALSE(sim.ground_contact().in_contact);
  EXPECT_EQ(sim.ground_contact().touchdowns, 0);
}

TEST(GroundContact, WithoutAGroundTheVehicleFallsThroughZero) {
  MultirotorSim sim(neo_hexacopter());  // the library default: no ground
  sim.set_motors_armed(false);
  sim.set_rotor_speeds(RotorVector::Zero(6));
  for (int i = 0; i < 500; ++i) sim.step();
  EXPECT_LT(sim.state().position_m.z(), -1.0);
  EXPECT_FALSE(sim.ground_contact().has_ground);
}

TEST(AttitudeDelay, DelayedPlantIsTheUndelayedOneShiftedByTheDelay) {
  SimSettings delayed_settings;
  delayed_settings.command_delay_s = 0.04;
  MultirotorSim plain(neo_hexacopter());
  MultirotorSim delayed(neo_hexacopter(), delayed_settings);
  const AttitudeCommand step{0.2, -0.1, 0.3, 36.0};
  plain.set_command(step);
  delayed.set_command(step);
  for (int i = 0; i < 40; ++i) delayed.step();  // 40 ms of the old (hover) command
  EXPECT_NEAR(delayed.state().position_m.norm(), 0.0, 1e-9);
  for (int i = 0; i < 500; ++i) {
    plain.step();
    delayed.step();
    const VehicleState a = plain.state(), b = delayed.state();
    ASSERT_NEAR((a.position_m - b.position_m).norm(), 0.0, 1e-9) << i;
    ASSERT_NEAR(a.attitude.angularDistance(b.attitude), 0.0, 1e-9) << i;
  }
}

TEST(GroundContact, StepWithContactAndDelayDoesNotAllocate) {
  SimSettings settings = with_ground();
  settings.command_delay_s = 0.03;
  MultirotorSim sim(neo_hexacopter(), settings);
  sim.reset_on_ground(VehicleState{});
  test::AllocationScope scope;
  sim.set_command(AttitudeCommand{0.1, 0.0, 0.0, 40.0});
  for (int i = 0; i < 2000; ++i) sim.step();
  EXPECT_EQ(scope.count(), 0);
  EXPECT_GT(sim.state().position_m.z(), 0.1);
}

}  // namespace
}  // namespace mavmpc
