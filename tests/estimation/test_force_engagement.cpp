// The engagement ramp with its significance gate (estimation/force_engagement.hpp): the ramp
// holds back an estimate the filter rates as noise; one many sigma from zero passes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/estimation/force_engagement.hpp"

namespace mavmpc {
namespace {

const Eigen::Matrix3d kOneNewtonSigma = Eigen::Matrix3d::Identity();

TEST(ForceEngagement, TheRampAloneIsASmoothstepOverItsLength) {
  ForceEngagementSettings s;
  s.ramp_s = 1.0;
  s.pass_sigma = 0.0;
  ForceEngagementRamp ramp(s);
  const Vec3 f(4.0, 0.0, 0.0);
  EXPECT_EQ(ramp.apply(f, kOneNewtonSigma, 0.5).x(), 0.0);               // weight at t = 0
  EXPECT_DOUBLE_EQ(ramp.apply(f, kOneNewtonSigma, 0.5).x(), 4.0 * 0.5);  // s = 0.5: 0.5
  EXPECT_EQ(ramp.apply(f, kOneNewtonSigma, 0.5).x(), 4.0);
}

TEST(ForceEngagement, AnEstimateManySigmaFromZeroPassesAtOnce) {
  ForceEngagementSettings s;  // ramp 1 s, pass 2 sigma (full at 4)
  ForceEngagementRamp ramp(s);
  // 3.8 N against sigma 0.5 N on x: d = 7.6.
  Eigen::Matrix3d p = Eigen::Matrix3d::Identity() * 25.0;
  p(0, 0) = 0.25;
  EXPECT_EQ(ramp.apply(Vec3(3.8, 0.0, 0.0), p, 0.01), Vec3(3.8, 0.0, 0.0));
  // The same force along an axis still uncertain to 5 N (d = 0.76) is held back by the ramp.
  // 0.01 s into the ramp its weight is s^2 (3 - 2 s) with s = 0.01.
  const double w = 0.01 * 0.01 * (3.0 - 0.02);
  EXPECT_NEAR(ramp.apply(Vec3(0.0, 3.8, 0.0), p, 0.01).y(), 3.8 * w, 1e-15);
}

TEST(ForceEngagement, TheGateUsesTheMahalanobisDistanceAndRisesSmoothly) {
  ForceEngagementSettings s;
  s.pass_sigma = 2.0;
  const ForceEngagementRamp ramp(s);
  EXPECT_EQ(ramp.gate_weight(2.0), 0.0);
  EXPECT_DOUBLE_EQ(ramp.gate_weight(3.0), 0.5);
  EXPECT_EQ(ramp.gate_weight(4.0), 1.0);
  EXPECT_EQ(ramp.gate_weight(50.0), 1.0);
  // Correlated covariance: d = sqrt(F' P^-1 F), not the per-axis ratio. P = [[1, .9], [.9, 1]]
  // and F = (1, -1): F' P^-1 F = 2 / (1 - 0.9) = 20, d = 4.47: passes though each axis is 1 sigma.
  Eigen::Matrix3d p = Eigen::Matrix3d::Identity();
  p(0, 1) = p(1, 0) = 0.9;
  ForceEngagementRamp fresh(s);
  EXPECT_EQ(fresh.apply(Vec3(1.0, -1.0, 0.0), p, 0.01), Vec3(1.0, -1.0, 0.0));
  // Along the correlation (F = (1, 1)): F' P^-1 F = 2 / 1.9, d = 1.03: held back.
  ForceEngagementRamp fresh2(s);
  EXPECT_EQ(fresh2.apply(Vec3(1.0, 1.0, 0.0), p, 0.01), Vec3::Zero());
}

TEST(ForceEngagement, ABrokenCovarianceLeavesTheRampInCharge) {
  ForceEngagementSettings s;
  ForceEngagementRamp ramp(s);
  Eigen::Matrix3d nan = Eigen::Matrix3d::Identity();
  nan(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ramp.apply(Vec3(50.0, 0.0, 0.0), nan, 0.01), Vec3::Zero());
  // A singular one (no Cholesky factor) too: 0.01 s in, the ramp's weight.
  EXPECT_NEAR(ramp.apply(Vec3(50.0, 0.0, 0.0), Eigen::Matrix3d::Zero(), 0.01).x(),
              50.0 * 0.01 * 0.01 * (3.0 - 0.02), 1e-12);
}

TEST(ForceEngagement, SettingsAreValidated) {
  ForceEngagementSettings s;
  s.pass_sigma = -1.0;
  try {
    ForceEngagementRamp ramp(s);
    FAIL() << "a negative pass_sigma was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("engagement_pass_sigma"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mavmpc
