// The cascaded PID baseline as a unit: limits, anti-windup, disturbance feed-forward, yaw wrap,
// bad input. Closed-loop flight on the full simulator is in tests/experiment.
#include <gtest/gtest.h>

#include <cmath>

#include "mavmpc/control/pid_controller.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/model/command_limits.hpp"

namespace mavmpc {
namespace {

struct Fixture {
  VehicleParams vehicle = neo_hexacopter();
  PidController pid{vehicle, PidSettings{}};
  ReferenceHorizon horizon{0, 0.1};

  ControllerOutput tick(const VehicleState& s, const ReferencePoint& ref,
                        const Vec3& force = Vec3::Zero()) {
    horizon.points[0] = ref;
    ControllerInput in;
    in.state = s;
    in.reference = &horizon;
    in.external_force_n = force;
    return pid.update(in);
  }
};

void expect_within_limits(const AttitudeCommand& c, const VehicleParams& v) {
  EXPECT_TRUE(within_limits(c, v.limits))
      << c.roll_rad << " " << c.pitch_rad << " " << c.yaw_rate_radps << " " << c.thrust_n;
}

TEST(PidController, AtTheReferenceItCommandsLevelHover) {
  Fixture f;
  ReferencePoint ref;
  ref.position_m = Vec3(1, 2, 3);
  VehicleState s;
  s.position_m = ref.position_m;
  const ControllerOutput out = f.tick(s, ref);
  EXPECT_EQ(out.status, ControllerStatus::kOk);
  EXPECT_NEAR(out.command.thrust_n, f.vehicle.mass_kg * kGravity, 1e-9);
  EXPECT_NEAR(out.command.roll_rad, 0.0, 1e-12);
  EXPECT_NEAR(out.command.pitch_rad, 0.0, 1e-12);
  EXPECT_NEAR(out.command.yaw_rate_radps, 0.0, 1e-12);
  EXPECT_FALSE(out.saturated);
}

TEST(PidController, PositionErrorTiltsTowardsTheReference) {
  Fixture f;
  ReferencePoint ref;
  ref.position_m = Vec3(0.1, 0, 0);
  VehicleState s;
  const ControllerOutput out = f.tick(s, ref);
  // a_x = kv * kp * 0.1; pitch = atan(a_x / g) (positive pitch accelerates towards +x).
  const PidSettings g;
  const double ax = g.velocity_p.x() * g.position_p.x() * 0.1;
  EXPECT_NEAR(out.command.pitch_rad, std::atan2(ax, kGravity), 1e-9);
  EXPECT_NEAR(out.command.roll_rad, 0.0, 1e-12);
  // +y error: negative roll (R e_z = (theta, -phi, 1) at small angles).
  ref.position_m = Vec3(0, 0.1, 0);
  Fixture f2;
  EXPECT_LT(f2.tick(s, ref).command.roll_rad, -0.01);
}

TEST(PidController, HeadingRotatesTheAttitudeCommand) {
  // Facing +y (yaw 90 deg), a +x position error needs a roll (body y points to -x).
  Fixture f;
  ReferencePoint ref;
  ref.position_m = Vec3(0.1, 0, 0);
  ref.yaw_rad = kPi / 2;
  VehicleState s;
  s.attitude = quaternion_from_euler({0, 0, kPi / 2});
  const ControllerOutput out = f.tick(s, ref);
  EXPECT_GT(out.command.roll_rad, 0.01);
  EXPECT_NEAR(out.command.pitch_rad, 0.0, 1e-9);
  // The thrust direction from (roll, pitch, yaw) points towards +x.
  const Vec3 z =
      quaternion_from_euler({out.command.roll_rad, out.command.pitch_rad, kPi / 2}) * Vec3::UnitZ();
  EXPECT_GT(z.x(), 0.01);
  EXPECT_NEAR(z.y(), 0.0, 1e-9);
}

TEST(PidController, CancelsTheEstimatedExternalForce) {
  Fixture f;
  ReferencePoint ref;
  VehicleState s;
  const Vec3 force(5.0, -2.0, 1.0);  // N, e.g. wind drag
  const ControllerOutput out = f.tick(s, ref, force);
  // Required thrust vector m g e_z - F: its direction and magnitude.
  const Vec3 t = f.vehicle.mass_kg * kGravity * Vec3::UnitZ() - force;
  EXPECT_NEAR(out.command.thrust_n, t.norm(), 1e-9);
  const Vec3 z =
      quaternion_from_euler({out.command.roll_rad, out.command.pitch_rad, 0}) * Vec3::UnitZ();
  EXPECT_TRUE(z.isApprox(t.normalized(), 1e-9));
}

TEST(PidController, FarAwayEveryCommandStaysInsideTheLimitsAndTheIntegratorDoesNotWindUp) {
  Fixture f;
  ReferencePoint ref;
  ref.position_m = Vec3(100, -80, 50);
  VehicleState s;
  for (int k = 0; k < 500; ++k) {
    s.time_s = 0.01 * k;
    const ControllerOutput out = f.tick(s, ref);
    expect_within_limits(out.command, f.vehicle);
    EXPECT_TRUE(out.saturated);
    const Vec3 z =
        quaternion_from_euler({out.command.roll_rad, out.command.pitch_rad, 0}) * Vec3::UnitZ();
    EXPECT_LE(std::acos(z.z()), kPi / 4 + 1e-9);  // tilt limit
  }
  // Saturated the whole time: conditional integration kept the integrator at zero.
  EXPECT_EQ(f.pid.integral().norm(), 0.0);
}

TEST(PidController, IntegratorIsClampedAndRemovesASteadyBias) {
  PidSettings g;
  g.integral_limit_mps2 = Vec3(0.5, 0.5, 0.5);
  VehicleParams v = neo_hexacopter();
  PidController pid(v, g);
  ReferenceHorizon h(0, 0.1);
  h.points[0].position_m = Vec3(0.02, 0, 0);  // small error: no saturation
  VehicleState s;
  ControllerInput in;
  in.reference = &h;
  for (int k = 0; k < 3000; ++k) {
    s.time_s = 0.01 * k;
    in.state = s;
    pid.update(in);
  }
  EXPECT_NEAR(pid.integral().x(), 0.5, 1e-12);  // clamped at the limit
  pid.reset();
  EXPECT_EQ(pid.integral().norm(), 0.0);
}

TEST(PidController, VerticalPriorityShortensTheHorizontalDemand) {
  Fixture f;
  ReferencePoint ref;
  ref.position_m = Vec3(0, 0, 0);
  ref.acceleration_mps2 = Vec3(8.0, 0, 1.5);  // feed-forward asks for more than the limit
  VehicleState s;
  const ControllerOutput out = f.tick(s, ref);
  expect_within_limits(out.command, f.vehicle);
  EXPECT_TRUE(out.saturated);
  // Vertical component kept: T cos(tilt) = m (g + 1.5) unless the thrust limit bites first.
  const double tz = out.command.thrust_n * std::cos(out.command.pitch_rad);
  EXPECT_NEAR(tz, f.vehicle.mass_kg * (kGravity + 1.5), 1e-6);
}

TEST(PidController, YawTakesTheShortWayAcrossPi) {
  Fixture f;
  ReferencePoint ref;
  ref.yaw_rad = -179.0 * kPi / 180.0;
  VehicleState s;
  s.attitude = quaternion_from_euler({0, 0, 179.0 * kPi / 180.0});
  const ControllerOutput out = f.tick(s, ref);
  EXPECT_GT(out.command.yaw_rate_radps, 0.0);
  EXPECT_NEAR(out.command.yaw_rate_radps, PidSettings{}.yaw_gain_per_s * 2.0 * kPi / 180.0, 1e-9);
}

TEST(PidController, NonFiniteInputGivesASafeHoverCommand) {
  Fixture f;
  ReferencePoint ref;
  VehicleState s;
  s.position_m.x() = std::nan("");
  ControllerOutput out = f.tick(s, ref);
  EXPECT_EQ(out.status, ControllerStatus::kInvalidInput);
  expect_within_limits(out.command, f.vehicle);
  EXPECT_NEAR(out.command.thrust_n, f.vehicle.hover_thrust_n(), 1e-9);

  VehicleState good;
  ref.acceleration_mps2.y() = INFINITY;
  out = f.tick(good, ref);
  EXPECT_EQ(out.status, ControllerStatus::kInvalidInput);
  expect_within_limits(out.command, f.vehicle);

  ref = ReferencePoint{};
  out = f.tick(good, ref, Vec3(std::nan(""), 0, 0));
  EXPECT_EQ(out.status, ControllerStatus::kInvalidInput);

  ControllerInput in;
  in.reference = nullptr;
  EXPECT_EQ(f.pid.update(in).status, ControllerStatus::kInvalidInput);
}

TEST(PidController, SettingsAreValidated) {
  PidSettings g;
  g.velocity_p.y() = 0.0;
  EXPECT_THROW(PidController(neo_hexacopter(), g), ConfigError);
  g = PidSettings{};
  g.tilt_max_rad = 2.0;
  EXPECT_THROW(PidController(neo_hexacopter(), g), ConfigError);
}

}  // namespace
}  // namespace mavmpc
