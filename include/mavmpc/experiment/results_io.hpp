#pragma once
/// \file Serialising runs: log.csv (one row per tick) and results.json (the keys of
/// docs/design.md).

#include <ostream>
#include <string>
#include <vector>

#include "mavmpc/experiment/closed_loop.hpp"

namespace mavmpc {

/// Writes the per-tick log with a header row: time, true and estimated state, reference,
/// command, solver status, iterations and solve time.
void write_log_csv(std::ostream& out, const RunResult& run);

/// The results.json object of one run: controller, scenario, seed, rmse_m {x,y,z,xyz} (each tick
/// alike), rmse_time_weighted_m {x,y,z,xyz} (each tick by the time to the next),
/// max_error_m, max_altitude_error_m, step {rise_time_s, overshoot_pct, settling_time_s} (step
/// scenarios; null otherwise), solve_time_us {mean,p50,p99,max}, saturation_fraction,
/// solver_failures, invalid_inputs, stale_state_ticks, deadline_misses, iteration_limits,
/// reference_limited_ticks, odometry_rejected,
/// odometry_outliers, crashed, crash_reason, complete, stop_reason, duration_s, reference
/// {peak_speed_mps, peak_acceleration_mps2}. Non-finite numbers are written as null. Pretty-printed
/// with the given indent.
std::string results_json(const RunResult& run, int indent = 2);

/// "reference limited on N ticks, N invalid inputs, N deadline misses, N solver failures" when
/// any of them is non-zero (the summary prints it), else empty.
std::string run_events_text(const RunSummary& summary);

/// A run that flew but could not follow the reference as given: the reference governor had to
/// limit it on some tick, the solver failed, the vehicle sank below its reference height
/// (sink_ticks) or the yaw reference was beyond the yaw-rate limit (`mavmpc run` exits 3,
/// docs/robustness.md).
bool could_not_follow(const RunSummary& summary);

/// A short human-readable summary table of runs (what `mavmpc run` prints).
std::string summary_table(const std::vector<const RunResult*>& runs);

}  // namespace mavmpc
