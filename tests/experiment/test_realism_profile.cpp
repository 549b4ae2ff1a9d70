// The realism profile through a scenario file: read from `realism:`, errors at the key's line,
// and a hover with it on is the calibrated figure's order, not the white-noise 0.13 cm.
#include <gtest/gtest.h>

#include <string>

#include "mavmpc/core/config_error.hpp"
#include "support/scenario_text.hpp"

namespace mavmpc {
namespace {

const char* kHover =
    "duration_s: 12\nseed: 2\ntrajectory: {type: hover, position_m: [0, 0, 1], yaw_deg: 0}\n"
    "metrics: {start_s: 4}\n";

TEST(RealismProfile, TheScenarioSectionTurnsItOnAndTheHoverFeelsIt) {
  const Scenario off = test::neo_scenario(kHover);
  EXPECT_FALSE(off.sim.realism.enabled);
  const Scenario on = test::neo_scenario(std::string(kHover) + "realism: {enabled: true}\n");
  EXPECT_TRUE(on.sim.realism.enabled);
  const RunResult a = test::fly("lmpc", off);
  const RunResult b = test::fly("lmpc", on);
  ASSERT_FALSE(a.summary.crashed);
  ASSERT_FALSE(b.summary.crashed) << b.summary.crash_reason;
  EXPECT_LT(a.summary.rmse.xyz, 0.003);
  // The calibrated profile: about 1.9 cm over seeds 1-5 (docs/simulator.md); one seed, 8 s.
  EXPECT_GT(b.summary.rmse.xyz, 0.008);
  EXPECT_LT(b.summary.rmse.xyz, 0.04);
}

// What `mavmpc compare --realism` flies: the profile on, and Dryden turbulence at the mean wind's
// speed in place of a Gauss-Markov one only where there is a horizontal mean wind.
TEST(RealismProfile, CompareRealismTurnsItOnAndPutsDrydenWhereThereIsAMeanWind) {
  const std::string wind =
      "wind: {mean_mps: [6, 8, 1], turbulence_intensity_mps: 1.0, "
      "turbulence_correlation_time_s: 1.0}\n";
  const Scenario windy = with_realism_profile(test::neo_scenario(std::string(kHover) + wind));
  EXPECT_TRUE(windy.sim.realism.enabled);
  EXPECT_EQ(windy.wind.turbulence_model, TurbulenceModel::kDryden);
  EXPECT_DOUBLE_EQ(windy.wind.dryden_w20_mps, 10.0);  // |(6, 8)|: the vertical part not counted
  EXPECT_DOUBLE_EQ(windy.wind.dryden_altitude_m, 1.0);
  EXPECT_DOUBLE_EQ(windy.wind.turbulence_intensity_mps, 0.0);
  const std::string still_air = "wind: {turbulence_intensity_mps: 1.0}\n";
  const Scenario gusty = with_realism_profile(test::neo_scenario(std::string(kHover) + still_air));
  EXPECT_TRUE(gusty.sim.realism.enabled);
  EXPECT_EQ(gusty.wind.turbulence_model, TurbulenceModel::kGaussMarkov);
  EXPECT_DOUBLE_EQ(gusty.wind.turbulence_intensity_mps, 1.0);
  const Scenario calm = with_realism_profile(test::neo_scenario(kHover));
  EXPECT_TRUE(calm.sim.realism.enabled);
  EXPECT_EQ(calm.wind.turbulence_model, TurbulenceModel::kGaussMarkov);
  EXPECT_DOUBLE_EQ(calm.wind.dryden_w20_mps, 0.0);
}

TEST(RealismProfile, ErrorsNameTheFileLineKeyValueAndRange) {
  try {
    test::neo_scenario(std::string(kHover) +
                       "realism:\n  enabled: true\n  motor_noise:\n    thrust_std_fraction: 0.7\n");
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("test.yaml:9: 'realism.motor_noise.thrust_std_fraction' "
                                         "= 0.7: must be in [0, 0.5]"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mavmpc
