#include "mavmpc/experiment/controller_factory.hpp"

#include "mavmpc/control/lmpc.hpp"
#include "mavmpc/control/nmpc.hpp"
#include "mavmpc/control/pid_controller.hpp"
#include "mavmpc/core/config_error.hpp"

namespace mavmpc {

std::vector<std::string> controller_names() { return {"pid", "lmpc", "nmpc"}; }

std::unique_ptr<Controller> make_controller(const std::string& name, const Scenario& scenario) {
  if (name == "pid") return std::make_unique<PidController>(scenario.vehicle, scenario.pid);
  if (name == "lmpc") return std::make_unique<LinearMpc>(scenario.vehicle, scenario.lmpc);
  if (name == "nmpc") return std::make_unique<NonlinearMpc>(scenario.vehicle, scenario.nmpc);
  std::string allowed;
  for (const auto& n : controller_names()) allowed += (allowed.empty() ? "" : ", ") + n;
  throw ConfigError("unknown controller '" + name + "': allowed: " + allowed);
}

}  // namespace mavmpc
