// Horizon scaling of both MPCs on both QP paths: `mavmpc bench --scenario
// config/scenarios/step_x.yaml --horizon N --qp-method M`'s closed-loop case (the bare
// controller over the shipped 2 m step, full simulator), for N = 10, 20, 40, 80, 160 over the
// same 2 s horizon (dt = 2 s / N). One benchmark iteration is one whole run; the counters are
// the per-tick median and p99 of the tick (feedback + preparation), the feedback and the
// preparation [us]. The host's speed drifts, so compare the two paths in the same run with the
// cases interleaved:
//
//   taskset -c 1 build/release/bench/mavmpc_bench --benchmark_filter=Scaling
//     --benchmark_repetitions=3 --benchmark_enable_random_interleaving=true

#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "mavmpc/control/lmpc.hpp"
#include "mavmpc/control/nmpc.hpp"
#include "mavmpc/experiment/closed_loop.hpp"
#include "mavmpc/experiment/controller_factory.hpp"
#include "mavmpc/experiment/scenario.hpp"

namespace mavmpc {
namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

// range(0): 0 LMPC, 1 NMPC; range(1): N; range(2): 0 condensed, 1 Riccati.
void BM_MpcScaling(benchmark::State& state) {
  Scenario scenario = load_scenario_file(MAVMPC_SOURCE_DIR "/config/scenarios/step_x.yaml");
  const int n = static_cast<int>(state.range(1));
  const double length_s = scenario.lmpc.horizon_steps * scenario.lmpc.dt_s;
  scenario.lmpc.horizon_steps = scenario.nmpc.horizon_steps = n;
  scenario.lmpc.dt_s = scenario.nmpc.dt_s = length_s / n;
  const QpMethod method = state.range(2) == 0 ? QpMethod::kCondensed : QpMethod::kRiccati;
  scenario.lmpc.qp_method = scenario.nmpc.qp_method = method;
  const std::string name = state.range(0) == 0 ? "lmpc" : "nmpc";
  std::unique_ptr<Controller> c = make_bare_controller(name, scenario);
  std::vector<double> tick, fb, prep;
  int not_ok = 0;
  for (auto _ : state) {
    const RunResult run = run_closed_loop(scenario, *c);
    for (const TickRecord& t : run.ticks) {
      not_ok += t.status != ControllerStatus::kOk;
      tick.push_back(t.info.solve_time_us);
      fb.push_back(t.info.feedback_time_us);
      prep.push_back(std::max(t.info.solve_time_us - t.info.feedback_time_us, 0.0));
    }
    state.counters["rmse_cm"] = 100.0 * run.summary.rmse.xyz;
  }
  state.counters["tick_p50_us"] = percentile(tick, 0.5);
  state.counters["tick_p99_us"] = percentile(tick, 0.99);
  state.counters["feedback_p50_us"] = percentile(fb, 0.5);
  state.counters["feedback_p99_us"] = percentile(fb, 0.99);
  state.counters["prepare_p50_us"] = percentile(prep, 0.5);
  state.counters["prepare_p99_us"] = percentile(prep, 0.99);
  state.counters["not_ok"] = not_ok;
  state.SetLabel(name + "/N" + std::to_string(n) + "/" + to_string(method));
}
BENCHMARK(BM_MpcScaling)
    ->ArgsProduct({{0, 1}, {10, 20, 40, 80, 160}, {0, 1}})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mavmpc
