#pragma once
/// \file Solve-time measurement of a controller's update() on the cases of the paper's QP
/// comparison (at the reference, 2 m away, 10 m away) and in closed loop. What `mavmpc bench`
/// prints; Google Benchmark programs in bench/ measure the same cases.

#include <string>
#include <vector>

#include "mavmpc/control/controller.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "mavmpc/flight/metrics.hpp"

namespace mavmpc {

struct SolveTimeCase {
  std::string name;         ///< e.g. "10 m away, warm"
  TimingStats update_us;    ///< wall time of update() [us]
  TimingStats feedback_us;  ///< the controller's own feedback-phase time [us] (0 if not split)
  /// update() minus its feedback phase: the preparation for the next tick [us]
  TimingStats preparation_us;
  double mean_iterations = 0.0;
};

/// Times `repetitions` calls of update() with the vehicle at rest at offset_m from a hover
/// reference at (0, 0, 1). warm: the controller keeps its warm start between calls (the
/// steady receding-horizon case); cold: reset() before every call (untimed).
SolveTimeCase time_static_case(Controller& controller, const std::string& name,
                               const Vec3& offset_m, bool warm, int repetitions);

/// The three static cases, warm and cold, and a closed-loop run of `scenario`.
std::vector<SolveTimeCase> time_controller(Controller& controller, const Scenario& scenario,
                                           int repetitions);

}  // namespace mavmpc
