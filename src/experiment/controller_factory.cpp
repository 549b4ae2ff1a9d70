#include "mavmpc/experiment/controller_factory.hpp"

#include "core/text_format.hpp"
#include "mavmpc/control/lmpc.hpp"
#include "mavmpc/control/nmpc.hpp"
#include "mavmpc/control/pid_controller.hpp"
#include "mavmpc/control/reference_governor.hpp"
#include "mavmpc/control/stale_state_watchdog.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/trajectory/trajectory_stats.hpp"

namespace mavmpc {

std::vector<std::string> controller_names() { return {"pid", "lmpc", "nmpc"}; }

std::vector<std::string> run_warnings(const Scenario& scenario, const std::string& controller) {
  std::vector<std::string> warnings;
  if (controller != "lmpc") return warnings;
  // Sampled at the control rate: the peak of a heading that turns for a tick or longer.
  const double yaw_rate_radps =
      trajectory_peaks(*scenario.trajectory, scenario.duration_s, 1.0 / scenario.control_rate_hz)
          .max_yaw_rate_radps;
  if (yaw_rate_radps > kLmpcTurningHeadingWarn_radps) {
    warnings.push_back(detail::format_text(
        "lmpc: the reference heading turns at up to %.2g rad/s; the linear MPC predicts in the "
        "heading-free frame of eq. 6 fixed at the current heading over its whole horizon, so a "
        "turning heading makes its prediction wrong (on a circle at 1 rad/s its error is 3.4 to "
        "3.9 times that at a fixed heading, docs/lmpc.md): use nmpc, or a fixed or slower heading",
        yaw_rate_radps));
  }
  return warnings;
}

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
