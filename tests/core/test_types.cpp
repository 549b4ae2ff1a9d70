#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/core/types.hpp"

namespace mavmpc {
namespace {

TEST(Types, EulerRoundTripAndConvention) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ang(-3.0, 3.0), pitch(-1.5, 1.5);
  for (int i = 0; i < 1000; ++i) {
    const EulerAngles e{ang(rng), pitch(rng), ang(rng)};
    const EulerAngles r = euler_from_quaternion(quaternion_from_euler(e));
    EXPECT_NEAR(r.roll_rad, e.roll_rad, 1e-9);
    EXPECT_NEAR(r.pitch_rad, e.pitch_rad, 1e-9);
    EXPECT_NEAR(r.yaw_rad, e.yaw_rad, 1e-9);
  }
  // Positive pitch tilts the body z axis towards +x (the thrust pushes forward), positive roll
  // towards -y: R e_z = (theta, -phi, 1) for small angles (the linearisation of section 4).
  const Vec3 tz = quaternion_from_euler({0.0, 0.1, 0.0}) * Vec3::UnitZ();
  EXPECT_NEAR(tz.x(), std::sin(0.1), 1e-12);
  const Vec3 rz = quaternion_from_euler({0.1, 0.0, 0.0}) * Vec3::UnitZ();
  EXPECT_NEAR(rz.y(), -std::sin(0.1), 1e-12);
  // Yaw turns body x towards world y.
  const Vec3 yx = quaternion_from_euler({0.0, 0.0, kPi / 2}) * Vec3::UnitX();
  EXPECT_NEAR(yx.y(), 1.0, 1e-12);
}

TEST(Types, WrapAngle) {
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(0.3), 0.3, 1e-15);
  EXPECT_NEAR(wrap_angle(-7.0), -7.0 + 2 * kPi, 1e-12);
}

TEST(Types, SkewIsCrossProduct) {
  const Vec3 a(1, -2, 3), b(0.5, 4, -1);
  EXPECT_TRUE((skew(a) * b).isApprox(a.cross(b)));
}

TEST(Types, FiniteChecks) {
  VehicleState s;
  EXPECT_TRUE(is_finite(s));
  s.velocity_mps.x() = std::nan("");
  EXPECT_FALSE(is_finite(s));
  AttitudeCommand c;
  EXPECT_TRUE(is_finite(c));
  c.thrust_n = INFINITY;
  EXPECT_FALSE(is_finite(c));
}

TEST(ConfigError, RangeDescriptions) {
  EXPECT_EQ(Range::positive().describe(), "> 0");
  EXPECT_EQ(Range::closed(-1, 2).describe(), "in [-1, 2]");
  EXPECT_FALSE(Range::positive().contains(0.0));
  EXPECT_FALSE(Range::any().contains(std::nan("")));
  try {
    require_in_range("f.yaml", "k", -2.0, Range::positive());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "f.yaml: 'k' = -2: must be > 0");
  }
}

}  // namespace
}  // namespace mavmpc
