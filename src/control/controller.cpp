#include "mavmpc/control/controller.hpp"

namespace mavmpc {

const char* to_string(ControllerStatus s) {
  switch (s) {
    case ControllerStatus::kOk:
      return "ok";
    case ControllerStatus::kIterationLimit:
      return "iteration_limit";
    case ControllerStatus::kSolverFailed:
      return "solver_failed";
    case ControllerStatus::kInvalidInput:
      return "invalid_input";
    case ControllerStatus::kStaleState:
      return "stale_state";
    case ControllerStatus::kDeadline:
      return "deadline";
    case ControllerStatus::kReferenceLimited:
      return "reference_limited";
  }
  return "unknown";
}

}  // namespace mavmpc
