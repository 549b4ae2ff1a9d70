// Nonlinear MPC timings (N = 20, dt = 0.1 s, NEO, RTI): the preparation phase, the feedback
// phase and their sum (one update), on a fixed problem (same state and reference every tick,
// warm) and in closed loop on the reduced plant (AttitudeLoopPlant) along an aggressive circle
// (radius 2 m at 3 m/s: 4.5 m/s^2 centripetal, with a 1 s ramp). Each call is also timed with
// std::chrono and the median and p99 are reported as counters (p50_us, p99_us), because the
// benchmark's own statistics are means over iterations.
//
// BM_NmpcClosedLoopAggressive runs the shipped aggressive_wind scenario (paper Fig. 7-8: the
// polynomial trajectory in an 11 m/s turbulent wind) on the full simulator with the observer,
// and reports the controller's own per-tick timings of that run.
//
// Run: build/release/bench/mavmpc_bench --benchmark_filter=Nmpc

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "mavmpc/control/nmpc.hpp"
#include "mavmpc/experiment/closed_loop.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "mavmpc/sim/attitude_loop_plant.hpp"
#include "mavmpc/trajectory/circle_trajectory.hpp"

namespace mavmpc {
namespace {

using Clock = std::chrono::steady_clock;

double us_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

void report(benchmark::State& state, const std::vector<double>& t, const char* prefix) {
  state.counters[std::string(prefix) + "p50_us"] = percentile(t, 0.5);
  state.counters[std::string(prefix) + "p99_us"] = percentile(t, 0.99);
  state.counters[std::string(prefix) + "max_us"] = percentile(t, 1.0);
}

NonlinearMpcSettings settings_for(int integrator) {
  NonlinearMpcSettings s;
  s.integrator = integrator == 0 ? IntegratorType::kRk4 : IntegratorType::kGaussLegendre4;
  return s;
}

// Fixed problem: `mavmpc bench`'s "2 m away in x": level, at rest, 2 m from a hover reference.
struct FixedProblem {
  ReferenceHorizon ref;
  ControllerInput in;
  explicit FixedProblem(const NonlinearMpcSettings& s) : ref(s.horizon_steps, s.dt_s) {
    for (auto& pt : ref.points) pt.position_m = Vec3(0.0, 0.0, 1.0);
    in.reference = &ref;
    in.state.position_m = Vec3(2.0, 0.0, 1.0);
  }
};

// A warm NMPC on the fixed problem (integrator from range(0)) and room for per-call timings.
struct WarmFixed {
  NonlinearMpcSettings settings;
  NonlinearMpc controller;
  FixedProblem problem;
  std::vector<double> times_us;
  explicit WarmFixed(const benchmark::State& state)
      : settings(settings_for(static_cast<int>(state.range(0)))),
        controller(neo_hexacopter(), settings),
        problem(settings) {
    for (int i = 0; i < 5; ++i) controller.update(problem.in);
    times_us.reserve(1 << 20);
  }
  // The timings' statistics and the integrator's name as the label.
  void report_to(benchmark::State& state) const {
    report(state, times_us, "");
    state.SetLabel(to_string(settings.integrator));
  }
};

// range(0): 0 RK4, 1 Gauss-Legendre. prepare() alone (linearise + condense + factorise).
void BM_NmpcPrepareFixed(benchmark::State& state) {
  WarmFixed w(state);
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const bool ok = w.controller.prepare(0.0);
    w.times_us.push_back(us_since(t0));
    benchmark::DoNotOptimize(ok);
  }
  w.report_to(state);
}
BENCHMARK(BM_NmpcPrepareFixed)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// feedback() alone: each iteration re-prepares (untimed, manual time) and times the feedback.
void BM_NmpcFeedbackFixed(benchmark::State& state) {
  WarmFixed w(state);
  int qp_iterations = 0;
  for (auto _ : state) {
    w.controller.prepare(0.0);
    const auto t0 = Clock::now();
    const ControllerOutput out = w.controller.feedback(w.problem.in);
    const double us = us_since(t0);
    w.times_us.push_back(us);
    state.SetIterationTime(us * 1e-6);
    benchmark::DoNotOptimize(out.command.thrust_n);
    qp_iterations = out.info.iterations;
  }
  w.report_to(state);
  state.counters["qp_iterations"] = qp_iterations;
}
BENCHMARK(BM_NmpcFeedbackFixed)->Arg(0)->Arg(1)->UseManualTime()->Unit(benchmark::kMicrosecond);

// One full update() = feedback + prepare (the RTI tick).
void BM_NmpcTickFixed(benchmark::State& state) {
  WarmFixed w(state);
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const ControllerOutput out = w.controller.update(w.problem.in);
    w.times_us.push_back(us_since(t0));
    benchmark::DoNotOptimize(out.command.thrust_n);
  }
  w.report_to(state);
}
BENCHMARK(BM_NmpcTickFixed)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Closed loop along the circle at 100 Hz; one benchmark iteration = one tick (the plant step is
// excluded with manual timing). Per-phase medians and p99 from the controller's own timing.
void BM_NmpcClosedLoopCircle(benchmark::State& state) {
  const VehicleParams v = neo_hexacopter();
  const NonlinearMpcSettings s = settings_for(static_cast<int>(state.range(0)));
  NonlinearMpc c(v, s);
  AttitudeLoopPlant plant(v);
  CircleSettings cs;
  cs.center_m = Vec3(-2.0, 0.0, 0.0);  // starts at the origin (start angle 0, radius 2)
  cs.radius_m = 2.0;
  cs.speed_mps = 3.0;
  cs.ramp_time_s = 1.0;
  const CircleTrajectory circle(cs);
  ReferenceHorizon ref(s.horizon_steps, s.dt_s);
  ControllerInput in;
  in.reference = &ref;
  std::vector<double> fb, prep, total;
  fb.reserve(1 << 20);
  prep.reserve(1 << 20);
  total.reserve(1 << 20);
  int failures = 0;
  double max_err = 0.0;
  for (auto _ : state) {
    in.state = plant.state();
    circle.sample_horizon(in.state.time_s, ref);
    const ControllerOutput out = c.update(in);
    if (out.status != ControllerStatus::kOk) ++failures;
    fb.push_back(out.info.feedback_time_us);
    prep.push_back(out.info.solve_time_us - out.info.feedback_time_us);
    total.push_back(out.info.solve_time_us);
    state.SetIterationTime(out.info.solve_time_us * 1e-6);
    if (in.state.time_s > 3.0) {
      max_err = std::max(max_err, (in.state.position_m - ref.now().position_m).norm());
    }
    plant.set_command(out.command);
    plant.advance(0.01);
  }
  report(state, total, "tick_");
  report(state, fb, "feedback_");
  report(state, prep, "prepare_");
  state.counters["not_ok"] = failures;
  state.counters["max_err_m"] = max_err;
  state.SetLabel(to_string(s.integrator));
}
BENCHMARK(BM_NmpcClosedLoopCircle)
    ->Arg(0)
    ->Arg(1)
    ->Iterations(3000)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

// The full closed loop of the shipped aggressive scenario (simulator, wind, odometry noise,
// observer): one benchmark iteration is one whole run; the counters are per tick.
void BM_NmpcClosedLoopAggressive(benchmark::State& state) {
  const Scenario scenario =
      load_scenario_file(MAVMPC_SOURCE_DIR "/config/scenarios/aggressive_wind.yaml");
  NonlinearMpc c(scenario.vehicle, scenario.nmpc);
  std::vector<double> fb, prep, total;
  int failures = 0;
  for (auto _ : state) {
    const RunResult run = run_closed_loop(scenario, c);
    for (const TickRecord& t : run.ticks) {
      if (t.status != ControllerStatus::kOk) ++failures;
      fb.push_back(t.info.feedback_time_us);
      prep.push_back(t.info.solve_time_us - t.info.feedback_time_us);
      total.push_back(t.info.solve_time_us);
    }
    state.counters["rmse_cm"] = 100.0 * run.summary.rmse.xyz;
  }
  report(state, total, "tick_");
  report(state, fb, "feedback_");
  report(state, prep, "prepare_");
  state.counters["not_ok"] = failures;
}
BENCHMARK(BM_NmpcClosedLoopAggressive)->Iterations(3)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mavmpc
