#pragma once
/// \file The closed-loop runner: plant, odometry, reference horizon and a controller at the
/// outer-loop rate, with the metrics of one run (paper §7).

#include <atomic>
#include <string>
#include <vector>

#include "mavmpc/control/controller.hpp"
#include "mavmpc/experiment/metrics.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "mavmpc/sim/plant.hpp"

namespace mavmpc {

/// One outer-loop tick as logged in log.csv.
struct TickRecord {
  double time_s = 0.0;
  VehicleState truth;        ///< true plant state at the tick
  VehicleState estimate;     ///< what the controller saw (odometry / observer output)
  ReferencePoint reference;  ///< reference at the tick
  Vec3 external_force_est_n = Vec3::Zero();  ///< F_ext given to the controller [N]
  /// The force the observer should see: what the plant adds to the controllers' model, i.e.
  /// the wind's share of the rotor drag plus any direct external force, world frame [N].
  Vec3 external_force_true_n = Vec3::Zero();
  Vec3 wind_mps = Vec3::Zero();  ///< wind at the vehicle [m/s]
  AttitudeCommand command;       ///< command sent
  ControllerStatus status = ControllerStatus::kOk;
  SolverInfo info;
  bool saturated = false;
  bool odometry_fresh = true;  ///< a new odometry message arrived for this tick
  bool odometry_rejected =
      false;                      ///< it was rejected (observer: non-finite, out of order, outlier)
  bool odometry_outlier = false;  ///< it was rejected by the observer's outlier gate
  bool landed = false;  ///< the land detector had fired: the rotors idle, no controller update
};

/// The figures of one run (the results.json keys of docs/design.md).
struct RunSummary {
  RmseResult rmse;  ///< over [metrics_start_s, end] [m], each tick alike
  /// The same window, each tick weighted by the time to the next tick (rmse_time_weighted): on
  /// `mavmpc run`'s even ticks equal to rmse; over MAVLink it counts a stall for how long it was.
  RmseResult rmse_time_weighted;
  double max_error_m = 0.0;           ///< over the same window [m]
  double max_altitude_error_m = 0.0;  ///< max |z - z_ref| over the same window [m]
  std::optional<StepMetrics> step;    ///< step scenarios only
  TimingStats solve_time_us;          ///< controller update time per tick [us]
  /// RMS of (estimated - true) F_ext over the metrics window, per axis and of the norm [N];
  /// NaN without an observer.
  RmseResult force_error_n;
  double saturation_fraction = 0.0;
  /// RMS tick-to-tick change of the roll/pitch and thrust commands over the metrics window.
  CommandSmoothness command_smoothness;
  double max_tilt_rad = 0.0;        ///< largest true tilt (body z from world z) in the window [rad]
  int solver_failures = 0;          ///< ticks with kSolverFailed
  int invalid_inputs = 0;           ///< ticks with kInvalidInput
  int stale_state_ticks = 0;        ///< ticks with kStaleState (the watchdog held a safe hover)
  int deadline_misses = 0;          ///< ticks with kDeadline (the time budget cut the solver short)
  int iteration_limits = 0;         ///< ticks with kIterationLimit
  int reference_limited_ticks = 0;  ///< ticks with kReferenceLimited (the governor acted)
  int odometry_rejected = 0;        ///< odometry messages not passed to the controller
  int odometry_outliers = 0;        ///< of those, rejected by the observer's outlier gate
  /// Ticks more than safety.max_sink_m below the lowest reference height since the vehicle
  /// first reached it (a vehicle that cannot hold its height), and the deepest such sink [m].
  int sink_ticks = 0;
  double max_sink_m = 0.0;
  /// Ticks whose reference turns faster than the vehicle's yaw-rate limit (it falls behind).
  int yaw_rate_infeasible_ticks = 0;
  bool crashed = false;
  std::string crash_reason;  ///< empty unless crashed
  /// Ground contact (plants with a ground): touchdowns since the start, and the downward speed
  /// [m/s] and tilt [rad] of the last one.
  int touchdowns = 0;
  double touchdown_speed_mps = 0.0;
  double touchdown_tilt_rad = 0.0;
  /// The hardest touchdown (fastest downward), e.g. the first of a landing that hops [m/s], [s].
  double hardest_touchdown_speed_mps = 0.0;
  double hardest_touchdown_time_s = 0.0;
  /// The land detector fired (a trajectory with `land:`) and the rotors were cut to idle at
  /// landed_time_s [s]; the tracking figures cover the flight up to then.
  bool landed = false;
  double landed_time_s = 0.0;
  /// False when the run was stopped before its duration (a stop request, e.g. SIGINT); the
  /// ticks flown are all there and the metrics are over them.
  bool complete = true;
  std::string stop_reason;  ///< empty unless !complete
  double duration_s = 0.0;  ///< simulated time actually flown [s]
  double reference_peak_speed_mps = 0.0;
  double reference_peak_acceleration_mps2 = 0.0;
};

struct RunResult {
  std::string controller;
  std::string scenario;
  std::uint64_t seed = 0;
  std::vector<TickRecord> ticks;
  RunSummary summary;
};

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

/// Recomputes the summary from the ticks (used by run_closed_loop; exposed for tests).
RunSummary summarize(const Scenario& scenario, const std::vector<TickRecord>& ticks);

}  // namespace mavmpc
