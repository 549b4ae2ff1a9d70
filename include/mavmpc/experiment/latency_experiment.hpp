#pragma once
/// \file The latency experiment of `mavmpc compare`: one scenario (the 2 m/s circle,
/// config/scenarios/circle_latency.yaml) flown at several odometry latencies with the state
/// predictor on and off, for every controller (docs/simulator.md, "Latency and the state
/// predictor").

#include <string>
#include <vector>

#include "mavmpc/experiment/closed_loop.hpp"
#include "mavmpc/experiment/comparison.hpp"
#include "mavmpc/experiment/scenario.hpp"

namespace mavmpc {

/// One variant of the base scenario.
struct LatencyCase {
  double latency_s = 0.0;   ///< odometry latency [s]
  bool compensated = true;  ///< state predictor on
};

/// The variants: every latency with the predictor on and off, in that order. The scenario names
/// are "<base>_<ms>ms_on" / "_off"; the base's own sensor latency is replaced.
std::vector<Scenario> latency_scenarios(const Scenario& base,
                                        const std::vector<double>& latencies_s,
                                        std::vector<LatencyCase>* cases);

/// The report section (markdown): per controller and latency the RMSE with and without the
/// predictor and each as a multiple of the same controller's RMSE at 0 ms with the predictor,
/// and the target (<= 1.5x at 20 ms for the MPCs). runs[i] belongs to cases[i % cases]
/// in controller-major order (as comparison_jobs lays them out with one seed).
std::string latency_report(const std::vector<RunResult>& runs,
                           const std::vector<LatencyCase>& cases, const std::string& plot_note);

/// The jobs: for every controller (outer) every case (inner), seed `seed`.
std::vector<ComparisonJob> latency_jobs(const std::vector<std::string>& controllers,
                                        std::size_t cases, std::uint64_t seed);

/// latency.json: [{controller, latency_ms, compensated, rmse_m, max_error_m, crashed}, ...].
std::string latency_json(const std::vector<RunResult>& runs, const std::vector<LatencyCase>& cases);

}  // namespace mavmpc
