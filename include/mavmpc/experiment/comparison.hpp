#pragma once
/// \file The paper's comparison (§7): every experiment for every controller over several seeds,
/// spread over threads, aggregated (mean ± standard deviation) and reported side by side with
/// the paper's figures.

#include <functional>
#include <string>
#include <vector>

#include "mavmpc/experiment/closed_loop.hpp"
#include "mavmpc/experiment/scenario.hpp"

namespace mavmpc {

/// One closed-loop run to do.
struct ComparisonJob {
  std::size_t scenario_index = 0;  ///< into the scenario list
  std::string controller;
  std::uint64_t seed = 1;
};

/// Every (scenario, controller, seed) with seeds 1..seeds.
std::vector<ComparisonJob> comparison_jobs(std::size_t scenarios,
                                           const std::vector<std::string>& controllers, int seeds);

/// Called after each finished run with (done, total, the run) from the worker that ran it,
/// under a lock; for a progress line.
using ComparisonProgress = std::function<void(int done, int total, const RunResult& run)>;

/// Runs the jobs on `threads` worker threads (each builds its own controller; nothing is
/// shared). Results are in job order whatever the scheduling. Throws ConfigError for an unknown
/// controller before any run starts.
std::vector<RunResult> run_comparison(const std::vector<Scenario>& scenarios,
                                      const std::vector<ComparisonJob>& jobs, int threads,
                                      const ComparisonProgress& progress = {});

/// Mean and sample standard deviation of one figure over seeds (std 0 for one seed; NaN values
/// are left out and counted).
struct MeanStd {
  double mean = 0.0;
  double std = 0.0;
  int count = 0;    ///< finite values used
  int missing = 0;  ///< non-finite values left out
};
MeanStd mean_std(const std::vector<double>& values);

/// The aggregated figures of one (scenario, controller) pair.
struct ComparisonAggregate {
  std::string scenario;
  std::string controller;
  int runs = 0;
  int crashed = 0;
  MeanStd rmse_x_m, rmse_y_m, rmse_z_m, rmse_xyz_m, max_error_m, max_altitude_error_m;
  MeanStd rise_time_s, overshoot_pct, settling_time_s;  ///< step scenarios
  MeanStd solve_mean_us, solve_p99_us, solve_max_us;
  MeanStd saturation_fraction, force_error_n;
  /// RMS tick-to-tick command change (RunSummary::command_smoothness) and the flown peak tilt.
  MeanStd roll_pitch_jitter_rad, thrust_jitter_n, max_tilt_rad;
  int solver_failures = 0;
  int reference_limited_ticks = 0;        ///< summed over the runs (the governor acted)
  double reference_peak_speed_mps = 0.0;  ///< of the scenario's reference
  double reference_peak_acceleration_mps2 = 0.0;
};

/// One aggregate per (scenario, controller) present in runs, in first-seen order.
std::vector<ComparisonAggregate> aggregate_runs(const std::vector<RunResult>& runs);

/// results.json of a comparison: {"runs": [per-run objects, the keys of results_json],
/// "aggregates": [per (scenario, controller): mean, std and count of each figure]}.
std::string comparison_json(const std::vector<RunResult>& runs,
                            const std::vector<ComparisonAggregate>& aggregates);

/// report.md: the paper's tables with a paper column and ours per controller, and an honest
/// account of where and why the results differ. plots_note says what happened to the plots.
/// timing_runs: runs of the aggressive trajectory made one at a time (no parallel runs sharing
/// the cores), whose per-tick solve times fill the computation table; when empty, the table
/// falls back to the parallel runs' figures and says so.
std::string comparison_report(const std::vector<ComparisonAggregate>& aggregates, int seeds,
                              const std::string& plots_note,
                              const std::vector<RunResult>& timing_runs = {});

}  // namespace mavmpc
