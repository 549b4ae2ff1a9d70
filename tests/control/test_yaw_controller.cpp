// Yaw-rate law: P on the wrapped yaw error plus feed-forward, clamped.

#include <gtest/gtest.h>

#include <limits>

#include "mavmpc/control/yaw_controller.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/core/types.hpp"

namespace mavmpc {
namespace {

YawController make(double gain, double limit, bool ff = true) {
  YawControllerSettings s;
  s.yaw_gain_per_s = gain;
  s.rate_limit_radps = limit;
  s.use_feedforward = ff;
  return YawController(s);
}

TEST(YawController, ProportionalOnTheErrorPlusFeedForward) {
  const YawController c = make(2.0, 10.0);
  bool sat = true;
  EXPECT_DOUBLE_EQ(c.command(0.1, 0.3, 0.0, &sat), 2.0 * 0.2);
  EXPECT_FALSE(sat);
  EXPECT_DOUBLE_EQ(c.command(0.3, 0.3, 0.25), 0.25);
  EXPECT_DOUBLE_EQ(make(2.0, 10.0, false).command(0.3, 0.3, 0.25), 0.0);
}

TEST(YawController, ErrorIsWrappedTheShortWayRound) {
  const YawController c = make(1.0, 10.0);
  // From +170 deg to -170 deg is +20 deg, not -340 deg.
  EXPECT_NEAR(c.command(170.0 * kPi / 180.0, -170.0 * kPi / 180.0, 0.0), 20.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(c.command(-170.0 * kPi / 180.0, 170.0 * kPi / 180.0, 0.0), -20.0 * kPi / 180.0,
              1e-12);
}

TEST(YawController, OutputIsClampedAndReportsSaturation) {
  const YawController c = make(5.0, 1.0);
  bool sat = false;
  EXPECT_DOUBLE_EQ(c.command(0.0, 1.0, 0.0, &sat), 1.0);
  EXPECT_TRUE(sat);
  EXPECT_DOUBLE_EQ(c.command(0.0, -1.0, -0.5, &sat), -1.0);
  EXPECT_TRUE(sat);
}

TEST(YawController, NonFiniteInputGivesZero) {
  const YawController c = make(2.0, 1.0);
  EXPECT_EQ(c.command(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0), 0.0);
  EXPECT_EQ(c.command(0.0, 0.0, std::numeric_limits<double>::infinity()), 0.0);
}

TEST(YawController, SettingsAreValidated) {
  YawControllerSettings s;
  s.rate_limit_radps = 0.0;
  EXPECT_THROW(YawController{s}, ConfigError);
  s = YawControllerSettings{};
  s.yaw_gain_per_s = -1.0;
  EXPECT_THROW(s.validate(), ConfigError);
}

}  // namespace
}  // namespace mavmpc
