#include "mavmpc/experiment/comparison.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "mavmpc/experiment/controller_factory.hpp"
#include "mavmpc/experiment/results_io.hpp"

namespace mavmpc {

std::vector<ComparisonJob> comparison_jobs(std::size_t scenarios,
                                           const std::vector<std::string>& controllers, int seeds) {
  std::vector<ComparisonJob> jobs;
  for (std::size_t s = 0; s < scenarios; ++s) {
    for (const std::string& c : controllers) {
      for (int k = 1; k <= seeds; ++k) jobs.push_back({s, c, static_cast<std::uint64_t>(k)});
    }
  }
  return jobs;
}

std::vector<RunResult> run_comparison(const std::vector<Scenario>& scenarios,
                                      const std::vector<ComparisonJob>& jobs, int threads,
                                      const ComparisonProgress& progress) {
  // Fail on a bad controller name or settings before any work starts.
  for (const ComparisonJob& j : jobs) make_controller(j.controller, scenarios.at(j.scenario_index));

  std::vector<RunResult> results(jobs.size());
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  int done = 0;
  auto worker = [&]() {
    for (std::size_t i = next++; i < jobs.size(); i = next++) {
      Scenario s = scenarios[jobs[i].scenario_index];
      s.seed = jobs[i].seed;
      auto controller = make_controller(jobs[i].controller, s);
      results[i] = run_closed_loop(s, *controller);
      const std::lock_guard<std::mutex> lock(mutex);
      ++done;
      if (progress) progress(done, static_cast<int>(jobs.size()), results[i]);
    }
  };
  const int n = std::max(1, std::min<int>(threads, static_cast<int>(jobs.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  return results;
}

MeanStd mean_std(const std::vector<double>& values) {
  MeanStd m;
  double sum = 0.0;
  for (double v : values) {
    if (std::isfinite(v)) {
      sum += v;
      ++m.count;
    } else {
      ++m.missing;
    }
  }
  if (m.count == 0) {
    m.mean = m.std = std::nan("");
    return m;
  }
  m.mean = sum / m.count;
  double sq = 0.0;
  for (double v : values) {
    if (std::isfinite(v)) sq += (v - m.mean) * (v - m.mean);
  }
  m.std = m.count > 1 ? std::sqrt(sq / (m.count - 1)) : 0.0;
  return m;
}

std::vector<ComparisonAggregate> aggregate_runs(const std::vector<RunResult>& runs) {
  std::vector<std::pair<std::string, std::string>> order;
  std::map<std::pair<std::string, std::string>, std::vector<const RunResult*>> groups;
  for (const RunResult& r : runs) {
    const auto key = std::make_pair(r.scenario, r.controller);
    if (groups.find(key) == groups.end()) order.push_back(key);
    groups[key].push_back(&r);
  }
  std::vector<ComparisonAggregate> out;
  for (const auto& key : order) {
    const auto& g = groups[key];
    ComparisonAggregate a;
    a.scenario = key.first;
    a.controller = key.second;
    a.runs = static_cast<int>(g.size());
    auto collect = [&](auto get) {
      std::vector<double> v;
      for (const RunResult* r : g) v.push_back(get(r->summary));
      return mean_std(v);
    };
    const double nan = std::nan("");
    a.rmse_x_m = collect([](const RunSummary& s) { return s.rmse.x; });
    a.rmse_y_m = collect([](const RunSummary& s) { return s.rmse.y; });
    a.rmse_z_m = collect([](const RunSummary& s) { return s.rmse.z; });
    a.rmse_xyz_m = collect([](const RunSummary& s) { return s.rmse.xyz; });
    a.max_error_m = collect([](const RunSummary& s) { return s.max_error_m; });
    a.max_altitude_error_m = collect([](const RunSummary& s) { return s.max_altitude_error_m; });
    a.rise_time_s =
        collect([&](const RunSummary& s) { return s.step ? s.step->rise_time_s : nan; });
    a.overshoot_pct =
        collect([&](const RunSummary& s) { return s.step ? s.step->overshoot_pct : nan; });
    a.settling_time_s =
        collect([&](const RunSummary& s) { return s.step ? s.step->settling_time_s : nan; });
    a.solve_mean_us = collect([](const RunSummary& s) { return s.solve_time_us.mean; });
    a.solve_p99_us = collect([](const RunSummary& s) { return s.solve_time_us.p99; });
    a.solve_max_us = collect([](const RunSummary& s) { return s.solve_time_us.max; });
    a.saturation_fraction = collect([](const RunSummary& s) { return s.saturation_fraction; });
    a.force_error_n = collect([](const RunSummary& s) { return s.force_error_n.xyz; });
    a.roll_pitch_jitter_rad =
        collect([](const RunSummary& s) { return s.command_smoothness.roll_pitch_rad; });
    a.thrust_jitter_n = collect([](const RunSummary& s) { return s.command_smoothness.thrust_n; });
    a.max_tilt_rad = collect([](const RunSummary& s) { return s.max_tilt_rad; });
    a.reference_peak_speed_mps = g.front()->summary.reference_peak_speed_mps;
    a.reference_peak_acceleration_mps2 = g.front()->summary.reference_peak_acceleration_mps2;
    for (const RunResult* r : g) {
      a.crashed += r->summary.crashed ? 1 : 0;
      a.solver_failures += r->summary.solver_failures;
      a.reference_limited_ticks += r->summary.reference_limited_ticks;
    }
    out.push_back(a);
  }
  return out;
}

namespace {

nlohmann::json ms_json(const MeanStd& m) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  return {{"mean", num(m.mean)}, {"std", num(m.std)}, {"count", m.count}};
}

}  // namespace

std::string comparison_json(const std::vector<RunResult>& runs,
                            const std::vector<ComparisonAggregate>& aggregates) {
  nlohmann::json j;
  j["runs"] = nlohmann::json::array();
  for (const RunResult& r : runs) j["runs"].push_back(nlohmann::json::parse(results_json(r, -1)));
  j["aggregates"] = nlohmann::json::array();
  for (const ComparisonAggregate& a : aggregates) {
    j["aggregates"].push_back({{"scenario", a.scenario},
                               {"controller", a.controller},
                               {"runs", a.runs},
                               {"crashed", a.crashed},
                               {"solver_failures", a.solver_failures},
                               {"rmse_m",
                                {{"x", ms_json(a.rmse_x_m)},
                                 {"y", ms_json(a.rmse_y_m)},
                                 {"z", ms_json(a.rmse_z_m)},
                                 {"xyz", ms_json(a.rmse_xyz_m)}}},
                               {"max_error_m", ms_json(a.max_error_m)},
                               {"max_altitude_error_m", ms_json(a.max_altitude_error_m)},
                               {"step",
                                {{"rise_time_s", ms_json(a.rise_time_s)},
                                 {"overshoot_pct", ms_json(a.overshoot_pct)},
                                 {"settling_time_s", ms_json(a.settling_time_s)}}},
                               {"solve_time_us",
                                {{"mean", ms_json(a.solve_mean_us)},
                                 {"p99", ms_json(a.solve_p99_us)},
                                 {"max", ms_json(a.solve_max_us)}}},
                               {"saturation_fraction", ms_json(a.saturation_fraction)},
                               {"force_error_n", ms_json(a.force_error_n)},
                               {"command_smoothness",
                                {{"roll_pitch_rad", ms_json(a.roll_pitch_jitter_rad)},
                                 {"thrust_n", ms_json(a.thrust_jitter_n)}}},
                               {"max_tilt_rad", ms_json(a.max_tilt_rad)}});
  }
  return j.dump(2);
}

}  // namespace mavmpc
