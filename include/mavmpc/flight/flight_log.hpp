#pragma once
/// \file What a flight logs and how it is summed up: the record of each outer-loop tick, the
/// figures of a run (the results.json keys of docs/design.md) and the function that computes
/// them, shared by the simulator's runner and `mavmpc fly`.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mavmpc/control/controller.hpp"
#include "mavmpc/core/types.hpp"
#include "mavmpc/flight/flight_plan.hpp"
#include "mavmpc/flight/metrics.hpp"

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

/// The figures of a flight from its ticks ("truth" is the vehicle's own estimate on a real
/// vehicle). ground_height_m: where a ground stops the vehicle (a landing's reference aims below
/// it, so errors are measured from the reference clipped there); unset: no ground. The touchdown,
/// sink, crash and completion fields are the runner's and stay at their defaults here.
RunSummary summarize_flight(const FlightPlan& plan, const std::vector<TickRecord>& ticks,
                            std::optional<double> ground_height_m);

}  // namespace mavmpc
