// Linear MPC timings (N = 20, dt = 0.1 s, NEO): the bare box-QP solve and the full
// LinearMpc::update with the vehicle level and at rest at the reference, 2 m and 10 m away in x
// (the cases of `mavmpc bench`, which times the same bare controller), warm and cold, plus
// p50/p99/max of many single calls timed with std::chrono, a closed loop over a 10 m step on the
// hover model, and a dense 60 x 60 Cholesky factor + solve for scale (what an interior-point
// method pays per iteration).
//
// Run: build/lmpc/bench/mavmpc_bench --benchmark_filter=Lmpc --benchmark_repetitions=20
//        --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "mavmpc/control/lmpc.hpp"

namespace mavmpc {
namespace {

ReferenceHorizon hover_reference(const LinearMpcSettings& s) {
  ReferenceHorizon r(s.horizon_steps, s.dt_s);
  for (auto& pt : r.points) pt.position_m = Vec3(0.0, 0.0, 1.0);
  return r;
}

ControllerInput input_at_distance(double distance_m, const ReferenceHorizon& ref) {
  ControllerInput in;
  in.reference = &ref;
  in.state.position_m = Vec3(0.0, 0.0, 1.0) + Vec3(distance_m, 0.0, 0.0);
  return in;
}

double case_distance(int c) { return c == 0 ? 0.0 : (c == 1 ? 2.0 : 10.0); }

void set_label(benchmark::State& state, const char* extra) {
  const char* names[] = {"rest", "2m", "10m"};
  state.SetLabel(std::string(names[state.range(0)]) + "/" + extra);
}

// Full controller update. range(0): case, range(1): 1 warm (same problem each tick, the
// previous working set reused), 0 cold (reset before every update).
void BM_LmpcUpdate(benchmark::State& state) {
  const LinearMpcSettings s;
  LinearMpc c(neo_hexacopter(), s);
  const ReferenceHorizon ref = hover_reference(s);
  const ControllerInput in = input_at_distance(case_distance(state.range(0)), ref);
  const bool warm = state.range(1) == 1;
  c.update(in);
  int iterations = 0;
  for (auto _ : state) {
    if (!warm) c.reset();
    const ControllerOutput out = c.update(in);
    benchmark::DoNotOptimize(out.command.thrust_n);
    iterations = out.info.iterations;
  }
  state.counters["qp_iterations"] = iterations;
  state.counters["active_bounds"] = c.qp_info().active_bounds;
  set_label(state, warm ? "warm" : "cold");
}
BENCHMARK(BM_LmpcUpdate)->ArgsProduct({{0, 1, 2}, {1, 0}})->Unit(benchmark::kMicrosecond);

// The bare QP of the same cases.
void BM_LmpcQpSolve(benchmark::State& state) {
  const LinearMpcSettings s;
  LinearMpc c(neo_hexacopter(), s);
  const ReferenceHorizon ref = hover_reference(s);
  c.update(input_at_distance(case_distance(state.range(0)), ref));
  const Eigen::VectorXd g = c.condensed_gradient();
  BoxQpSolver qp(3 * s.horizon_steps);
  qp.set_hessian(c.condensed_hessian());
  const bool warm = state.range(1) == 1;
  qp.solve(g, c.input_lower_bounds(), c.input_upper_bounds(), false);
  for (auto _ : state) {
    const QpStatus st = qp.solve(g, c.input_lower_bounds(), c.input_upper_bounds(), warm);
    benchmark::DoNotOptimize(st);
  }
  state.counters["qp_iterations"] = qp.info().iterations;
  state.counters["active_bounds"] = qp.info().active_bounds;
  set_label(state, warm ? "warm" : "cold");
}
BENCHMARK(BM_LmpcQpSolve)->ArgsProduct({{0, 1, 2}, {1, 0}})->Unit(benchmark::kMicrosecond);

void report_percentiles(benchmark::State& state, std::vector<double>& us) {
  std::sort(us.begin(), us.end());
  auto pct = [&us](double p) {
    return us[std::min(us.size() - 1, static_cast<std::size_t>(p * (us.size() - 1) + 0.5))];
  };
  state.counters["p50_us"] = pct(0.5);
  state.counters["p99_us"] = pct(0.99);
  state.counters["max_us"] = us.back();
}

// p50/p99/max of single updates, each timed with std::chrono (same cases as BM_LmpcUpdate).
void BM_LmpcUpdatePercentiles(benchmark::State& state) {
  const LinearMpcSettings s;
  LinearMpc c(neo_hexacopter(), s);
  const ReferenceHorizon ref = hover_reference(s);
  const ControllerInput in = input_at_distance(case_distance(state.range(0)), ref);
  const bool warm = state.range(1) == 1;
  constexpr int kCalls = 20000;
  std::vector<double> us;
  us.reserve(kCalls);
  for (auto _ : state) {
    us.clear();
    for (int i = 0; i < kCalls; ++i) {
      if (!warm) c.reset();
      const auto t0 = std::chrono::steady_clock::now();
      const ControllerOutput out = c.update(in);
      const auto t1 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(out.command.thrust_n);
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
  }
  report_percentiles(state, us);
  set_label(state, warm ? "warm" : "cold");
}
BENCHMARK(BM_LmpcUpdatePercentiles)
    ->ArgsProduct({{0, 1, 2}, {1, 0}})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// Closed loop at 100 Hz over a 10 m step (plus 10 s of hover), the plant being the exact
// discretisation of the hover model at 10 ms; every update timed.
void BM_LmpcClosedLoopStep(benchmark::State& state) {
  const LinearMpcSettings s;
  const VehicleParams v = neo_hexacopter();
  LinearMpc c(v, s);
  const HoverModel plant = discretize_zoh(hover_model_continuous(v), 0.01);
  const ReferenceHorizon ref = hover_reference(s);
  constexpr int kTicks = 2000;
  std::vector<double> us;
  us.reserve(kTicks * 10);
  for (auto _ : state) {
    c.reset();
    HoverStateVector x = HoverStateVector::Zero();
    x.segment<3>(0) = Vec3(10.0, 0.0, 1.0);
    ControllerInput in;
    in.reference = &ref;
    for (int i = 0; i < kTicks; ++i) {
      in.state.time_s = 0.01 * i;
      in.state.position_m = x.segment<3>(0);
      in.state.velocity_mps = x.segment<3>(3);
      EulerAngles e;
      e.roll_rad = x(6);
      e.pitch_rad = x(7);
      in.state.attitude = quaternion_from_euler(e);
      const auto t0 = std::chrono::steady_clock::now();
      c.update(in);
      const auto t1 = std::chrono::steady_clock::now();
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      x = plant.a * x + plant.b * c.applied_input();
    }
  }
  report_percentiles(state, us);
}
BENCHMARK(BM_LmpcClosedLoopStep)->Iterations(10)->Unit(benchmark::kMillisecond);

// For scale: one dense Cholesky factorisation and solve of the 60 x 60 condensed Hessian.
void BM_LmpcDenseCholesky60(benchmark::State& state) {
  const LinearMpcSettings s;
  LinearMpc c(neo_hexacopter(), s);
  const Eigen::MatrixXd h = c.condensed_hessian();
  Eigen::MatrixXd work = h;
  Eigen::VectorXd rhs = Eigen::VectorXd::Ones(h.rows());
  for (auto _ : state) {
    work = h;
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(work);
    Eigen::VectorXd x = rhs;
    llt.solveInPlace(x);
    benchmark::DoNotOptimize(x.data());
  }
}
BENCHMARK(BM_LmpcDenseCholesky60)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace mavmpc
