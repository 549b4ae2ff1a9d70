// The command-limit rules of model/command_limits.hpp, against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mavmpc/model/command_limits.hpp"

namespace mavmpc {
namespace {

CommandLimits limits() {
  CommandLimits l;
  l.roll_max_rad = 0.5;
  l.pitch_max_rad = 0.4;
  l.yaw_rate_max_radps = 1.0;
  l.thrust_min_n = 5.0;
  l.thrust_max_n = 30.0;
  return l;
}

TEST(CommandLimits, HoverCommandIsLevelAtMgClampedIntoTheThrustBox) {
  VehicleParams v = neo_hexacopter();
  const AttitudeCommand h = hover_command(v);
  EXPECT_EQ(h.roll_rad, 0.0);
  EXPECT_EQ(h.pitch_rad, 0.0);
  EXPECT_EQ(h.yaw_rate_radps, 0.0);
  EXPECT_DOUBLE_EQ(h.thrust_n, v.mass_kg * 9.81);
  v.limits.thrust_max_n = 0.5 * v.mass_kg * 9.81;  // hover above the box: clamped to its top
  EXPECT_EQ(hover_command(v).thrust_n, v.limits.thrust_max_n);
  v.limits.thrust_max_n = 100.0;
  v.limits.thrust_min_n = 2.0 * v.mass_kg * 9.81;
  EXPECT_EQ(hover_command(v).thrust_n, v.limits.thrust_min_n);
}

TEST(CommandLimits, WithinLimitsHasOneToleranceOnEveryBound) {
  const CommandLimits l = limits();
  const double tol = kCommandLimitTolerance;
  EXPECT_EQ(tol, 1e-9);
  const AttitudeCommand inside{0.5, -0.4, 1.0, 30.0};  // exactly on the bounds
  EXPECT_TRUE(within_limits(inside, l));
  AttitudeCommand base = inside;
  base.thrust_n = 10.0;
  // Half a tolerance beyond a bound is inside, two tolerances beyond is outside.
  auto check = [&](double AttitudeCommand::*field, double bound, double sign) {
    AttitudeCommand c = base;
    c.*field = bound + sign * 0.5 * tol;
    EXPECT_TRUE(within_limits(c, l)) << c.*field;
    c.*field = bound + sign * 2.0 * tol;
    EXPECT_FALSE(within_limits(c, l)) << c.*field;
  };
  check(&AttitudeCommand::roll_rad, 0.5, 1.0);
  check(&AttitudeCommand::roll_rad, -0.5, -1.0);
  check(&AttitudeCommand::pitch_rad, 0.4, 1.0);
  check(&AttitudeCommand::yaw_rate_radps, -1.0, -1.0);
  check(&AttitudeCommand::thrust_n, 5.0, -1.0);
  check(&AttitudeCommand::thrust_n, 30.0, 1.0);
  AttitudeCommand c = inside;
  c.pitch_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(within_limits(c, l));
  c = inside;
  c.thrust_n = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(within_limits(c, l));
}

TEST(CommandLimits, ClampToLimitsClampsEachFieldAndKeepsInsideValues) {
  const CommandLimits l = limits();
  const AttitudeCommand c = clamp_to_limits({0.7, -0.9, -3.0, 40.0}, l);
  EXPECT_EQ(c.roll_rad, 0.5);
  EXPECT_EQ(c.pitch_rad, -0.4);
  EXPECT_EQ(c.yaw_rate_radps, -1.0);
  EXPECT_EQ(c.thrust_n, 30.0);
  const AttitudeCommand low = clamp_to_limits({-0.1, 0.2, 0.3, 1.0}, l);
  EXPECT_EQ(low.roll_rad, -0.1);
  EXPECT_EQ(low.pitch_rad, 0.2);
  EXPECT_EQ(low.yaw_rate_radps, 0.3);
  EXPECT_EQ(low.thrust_n, 5.0);
  EXPECT_TRUE(within_limits(c, l));
  EXPECT_TRUE(within_limits(low, l));
}

TEST(CommandLimits, TiltCompensationIsEq9WithTheAnglesLimited) {
  const CommandLimits l = limits();
  // Level: no compensation. Tilted inside the limits: T_z / (cos(phi) cos(theta)).
  EXPECT_EQ(tilt_compensated_thrust_n(20.0, 0.0, 0.0, l), 20.0);
  EXPECT_NEAR(tilt_compensated_thrust_n(20.0, 0.3, -0.2, l), 20.0 / (std::cos(0.3) * std::cos(0.2)),
              1e-12);
  // Beyond the limits the angles are limited first (the division stays well conditioned).
  EXPECT_NEAR(tilt_compensated_thrust_n(20.0, 1.4, -1.5, l), 20.0 / (std::cos(0.5) * std::cos(0.4)),
              1e-12);
  // The vertical part of the result is the requested one.
  const double t = tilt_compensated_thrust_n(12.0, 0.25, 0.35, l);
  EXPECT_NEAR(t * std::cos(0.25) * std::cos(0.35), 12.0, 1e-12);
}

}  // namespace
}  // namespace mavmpc
