#pragma once
// Shared helpers for closed-loop tests: a scenario from YAML text on the NEO (relative paths
// resolved against the shipped config/scenarios/), and one run of a named controller on it.
#include <string>

#include "mavmpc/experiment/closed_loop.hpp"
#include "mavmpc/experiment/controller_factory.hpp"
#include "mavmpc/experiment/scenario.hpp"

namespace mavmpc::test {

inline std::string shipped_scenario_dir() {
  return std::string(MAVMPC_SOURCE_DIR) + "/config/scenarios/";
}

/// The scenario `body` describes, flown by the shipped NEO (source name "test.yaml").
inline Scenario neo_scenario(const std::string& body) {
  return parse_scenario_yaml("vehicle: ../vehicles/neo.yaml\n" + body, "test.yaml",
                             shipped_scenario_dir());
}

/// One closed-loop run of the controller named `controller` (controller_names()) on s.
inline RunResult fly(const std::string& controller, const Scenario& s) {
  auto c = make_controller(controller, s);
  return run_closed_loop(s, *c);
}

}  // namespace mavmpc::test
