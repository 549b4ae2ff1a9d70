#include "mavmpc/experiment/controller_factory.hpp"

#include "mavmpc/control/lmpc.hpp"
#include "mavmpc/control/nmpc.hpp"
#include "mavmpc/control/pid_controller.hpp"
#include "mavmpc/control/reference_governor.hpp"
#include "mavmpc/control/stale_state_watchdog.hpp"
#include "mavmpc/core/config_error.hpp"

namespace mavmpc {

std::vector<std::string> controller_names() { return {"pid", "lmpc", "nmpc"}; }

std::unique_ptr<Controller> make_bare_controller(const std::string& name,
                                                 const Scenario& scenario) {
  // The controllers know the vehicle as the scenario's model faults make them believe it.
  const VehicleParams model = model_vehicle(scenario.vehicle, scenario.faults);
  if (name == "pid") return std::make_unique<PidController>(model, scenario.pid);
  if (name == "lmpc") return std::make_unique<LinearMpc>(model, scenario.lmpc);
  if (name == "nmpc") return std::make_unique<NonlinearMpc>(model, scenario.nmpc);
  std::string allowed;
  for (const auto& n : controller_names()) allowed += (allowed.empty() ? "" : ", ") + n;
  throw ConfigError("unknown controller '" + name + "': allowed: " + allowed);
}

std::unique_ptr<Controller> make_controller(const std::string& name, const Scenario& scenario) {
  const VehicleParams model = model_vehicle(scenario.vehicle, scenario.faults);
  auto governed = std::make_unique<ReferenceGovernor>(make_bare_controller(name, scenario), model,
                                                      scenario.reference_governor);
  return std::make_unique<StaleStateWatchdog>(std::move(governed), model, scenario.watchdog);
}

}  // namespace mavmpc
