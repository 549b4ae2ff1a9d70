#pragma once
/// \file Builds the controller a scenario names (pid, lmpc, nmpc) with the scenario's settings.

#include <memory>
#include <string>
#include <vector>

#include "mavmpc/control/controller.hpp"
#include "mavmpc/experiment/scenario.hpp"

namespace mavmpc {

/// The controller names make_controller accepts.
std::vector<std::string> controller_names();

/// The named controller behind the scenario's stale-state watchdog, built on the vehicle the
/// controllers believe in (model_vehicle: the vehicle file with the scenario's model faults).
/// Throws ConfigError for an unknown name (listing the allowed ones) or invalid settings.
std::unique_ptr<Controller> make_controller(const std::string& name, const Scenario& scenario);
/// The same controller without the watchdog.
std::unique_ptr<Controller> make_bare_controller(const std::string& name, const Scenario& scenario);

}  // namespace mavmpc
