#pragma once
/// \file Builds the controller a scenario names (controller_names()) with the scenario's settings,
/// inside the safety layers every run uses: stale-state watchdog -> reference governor ->
/// controller (control/stale_state_watchdog.hpp, control/reference_governor.hpp).

#include <memory>
#include <string>
#include <vector>

#include "mavmpc/control/controller.hpp"
#include "mavmpc/control/reference_governor.hpp"
#include "mavmpc/control/stale_state_watchdog.hpp"
#include "mavmpc/experiment/scenario.hpp"

namespace mavmpc {

/// The controller names make_controller accepts: the one list of controllers (the CLI's help and
/// `compare`'s default set are built from it).
std::vector<std::string> controller_names();

/// What a user should know before flying `scenario` with `controller` (printed by `mavmpc run`):
/// the LMPC with a heading that turns faster than kLmpcTurningHeadingWarn_radps, where its
/// heading-free frame (eq. 6), fixed at the current heading over the horizon, mispredicts.
std::vector<std::string> run_warnings(const Scenario& scenario, const std::string& controller);
/// [rad/s]: a 1 rad/s turn on a circle makes the LMPC's error 3.4 to 3.9 times that at a fixed
/// heading (docs/lmpc.md); 0.2 rad/s is within noise.
inline constexpr double kLmpcTurningHeadingWarn_radps = 0.2;

/// The named controller behind the scenario's reference governor and stale-state watchdog
/// (watchdog -> governor -> controller, all behind Controller), built on the vehicle the
/// controllers believe in (model_vehicle: the vehicle file with the scenario's model faults).
/// Throws ConfigError for an unknown name (listing the allowed ones) or invalid settings.
std::unique_ptr<Controller> make_controller(const std::string& name, const Scenario& scenario);
/// The same controller without the watchdog.
std::unique_ptr<Controller> make_bare_controller(const std::string& name, const Scenario& scenario);

}  // namespace mavmpc
