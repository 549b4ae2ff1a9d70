// The NMPC's optional cost override under `controller: nmpc:`: applied to the NMPC only and only
// for the weights given; everything else keeps the identical costs of the paper. Validated like
// every key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mavmpc/control/lmpc.hpp"
#include "mavmpc/control/nmpc.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/experiment/controller_factory.hpp"
#include "mavmpc/experiment/scenario.hpp"

namespace mavmpc {
namespace {

using ::testing::HasSubstr;

const std::string kConfigDir = std::string(MAVMPC_SOURCE_DIR) + "/config/scenarios/";
const std::string kBase = R"(vehicle: ../vehicles/neo.yaml
duration_s: 5
trajectory: {type: hover, position_m: [0, 0, 1]}
)";

Scenario parse(const std::string& text) {
  return parse_scenario_yaml(text, "test.yaml", kConfigDir);
}

void expect_same_cost(const LinearMpcSettings& l, const NonlinearMpcSettings& n) {
  EXPECT_EQ(n.q_position, l.q_position);
  EXPECT_EQ(n.q_velocity, l.q_velocity);
  EXPECT_EQ(n.q_attitude, l.q_attitude);
  EXPECT_EQ(n.r_command, l.r_command);
  EXPECT_EQ(n.r_delta_command, l.r_delta_command);
}

TEST(NmpcCostOverride, DefaultStaysIdenticalCosts) {
  for (const char* name :
       {"hover_no_wind", "hover_wind", "step_x", "step_x_large", "aggressive_wind"}) {
    const Scenario s = load_scenario_file(kConfigDir + name + ".yaml");
    expect_same_cost(s.lmpc, s.nmpc);
  }
  // Method settings alone do not touch the cost; a linear MPC weight still reaches the NMPC.
  const Scenario s = parse(kBase +
                           "controller:\n  lmpc: {q_velocity: [5, 6, 7]}\n"
                           "  nmpc: {integrator: gauss_legendre4}\n");
  EXPECT_EQ(s.nmpc.q_velocity, Vec3(5, 6, 7));
  expect_same_cost(s.lmpc, s.nmpc);
}

TEST(NmpcCostOverride, AppliedToTheNmpcOnlyAndOnlyWhereGiven) {
  const Scenario s = parse(kBase +
                           "controller:\n  lmpc: {q_velocity: [5, 6, 7]}\n"
                           "  nmpc:\n    q_position: [80, 80, 120]\n    r_command: [50, 50, 1]\n"
                           "    q_attitude: [10, 11]\n");
  const LinearMpcSettings defaults;
  // The NMPC: the given weights, the linear MPC's for the rest.
  EXPECT_EQ(s.nmpc.q_position, Vec3(80, 80, 120));
  EXPECT_EQ(s.nmpc.r_command, Vec3(50, 50, 1));
  EXPECT_EQ(s.nmpc.q_attitude, Eigen::Vector2d(10, 11));
  EXPECT_EQ(s.nmpc.q_velocity, Vec3(5, 6, 7));
  EXPECT_EQ(s.nmpc.r_delta_command, defaults.r_delta_command);
  // The linear MPC keeps its own.
  EXPECT_EQ(s.lmpc.q_position, defaults.q_position);
  EXPECT_EQ(s.lmpc.r_command, defaults.r_command);
  EXPECT_EQ(s.lmpc.q_attitude, defaults.q_attitude);
  EXPECT_EQ(s.lmpc.q_velocity, Vec3(5, 6, 7));

  // The controllers built from the scenario carry them.
  const auto nmpc = make_bare_controller("nmpc", s);
  const auto lmpc = make_bare_controller("lmpc", s);
  EXPECT_EQ(dynamic_cast<const NonlinearMpc&>(*nmpc).settings().q_position, Vec3(80, 80, 120));
  EXPECT_EQ(dynamic_cast<const LinearMpc&>(*lmpc).settings().q_position, defaults.q_position);
}

TEST(NmpcCostOverride, ValidatedLikeEveryKey) {
  auto error_of = [](const std::string& nmpc) {
    try {
      parse(kBase + "controller:\n  nmpc:\n" + nmpc);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    ADD_FAILURE() << "no ConfigError for " << nmpc;
    return std::string();
  };
  EXPECT_THAT(error_of("    r_command: [0, 50, 1]\n"), HasSubstr("controller.nmpc.r_command"));
  EXPECT_THAT(error_of("    q_position: [1, -2, 3]\n"), HasSubstr("-2"));
  EXPECT_THAT(error_of("    q_attitude: [1, 2, 3]\n"), HasSubstr("q_attitude"));
  EXPECT_THAT(error_of("    r_delta_command: [0.3, 0.3]\n"), HasSubstr("r_delta_command"));
  EXPECT_THAT(error_of("    q_positon: [1, 1, 1]\n"),
              HasSubstr("unknown key 'controller.nmpc.q_positon'"));
  // A horizon of its own is not offered: the NMPC keeps the linear MPC's N and dt.
  EXPECT_THAT(error_of("    horizon_steps: 10\n"), HasSubstr("horizon_steps"));
}

// `input_reference` is part of the cost both MPCs share: given under lmpc it reaches the NMPC
// too; under nmpc it is the NMPC's alone. The paper's steady state is the default.
TEST(NmpcCostOverride, InputReferenceIsSharedAndMayBeOverridden) {
  EXPECT_EQ(parse(kBase).lmpc.input_reference, InputReference::kSteadyState);
  EXPECT_EQ(parse(kBase).nmpc.input_reference, InputReference::kSteadyState);
  const Scenario both = parse(kBase + "controller:\n  lmpc: {input_reference: trajectory}\n");
  EXPECT_EQ(both.lmpc.input_reference, InputReference::kTrajectory);
  EXPECT_EQ(both.nmpc.input_reference, InputReference::kTrajectory);
  const Scenario nmpc_only = parse(kBase + "controller:\n  nmpc: {input_reference: trajectory}\n");
  EXPECT_EQ(nmpc_only.lmpc.input_reference, InputReference::kSteadyState);
  EXPECT_EQ(nmpc_only.nmpc.input_reference, InputReference::kTrajectory);
  try {
    parse(kBase + "controller:\n  lmpc: {input_reference: dynamic}\n");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("test.yaml:5"));
    EXPECT_THAT(e.what(), HasSubstr("controller.lmpc.input_reference"));
    EXPECT_THAT(e.what(), HasSubstr("dynamic"));
    EXPECT_THAT(e.what(), HasSubstr("trajectory"));
  }
}

}  // namespace
}  // namespace mavmpc
