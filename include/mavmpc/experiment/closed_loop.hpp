#pragma once
/// \file The closed-loop runner: plant, odometry, reference horizon and a controller at the
/// outer-loop rate, with the metrics of one run (paper §7).

#include <atomic>
#include <string>
#include <vector>

#include "mavmpc/control/controller.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "mavmpc/flight/flight_log.hpp"
#include "mavmpc/sim/plant.hpp"

namespace mavmpc {

/// Runs the scenario with the given controller on the full simulator (MultirotorSim built from
/// the scenario's vehicle, simulation settings, wind and seed): run_closed_loop(s, c, plant).
/// A stop request (set from a signal handler, so a lock-free atomic) ends the run after the tick
/// in flight with complete = false and stop_reason "stopped by request at t = ... s".
RunResult run_closed_loop(const Scenario& scenario, Controller& controller,
                          const std::atomic<bool>* stop_request = nullptr);

/// Runs the scenario on any plant. The run starts from the scenario's initial_state, or by
/// default at rest in hover at the trajectory's start point (on the ground, rotors idle, when the
/// trajectory starts with a take-off), with the scenario's faults injected. The controller gets
/// the latest odometry message the observer accepted (every finite one without an observer)
/// brought forward by the state predictor to the tick time plus the attitude delay (unless
/// `predictor.enabled: false`), its age (ControllerInput::state_age_s), the reference from that
/// time on, and the observer's F_ext through the engagement ramp. During a landing the land
/// detector cuts the thrust to idle. Never throws once the scenario is valid; a vehicle that
/// leaves the safety limits, crashes on touchdown or produces a non-finite state ends the run
/// with crashed = true. The plant must have been built for the scenario's vehicle.
RunResult run_closed_loop(const Scenario& scenario, Controller& controller, Plant& plant,
                          const std::atomic<bool>* stop_request = nullptr);

/// Recomputes the summary from the ticks (used by run_closed_loop; exposed for tests):
/// summarize_flight() with the scenario's ground.
RunSummary summarize(const Scenario& scenario, const std::vector<TickRecord>& ticks);

}  // namespace mavmpc
