#include "mavmpc/experiment/latency_experiment.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

namespace mavmpc {
namespace {

int to_ms(double s) { return static_cast<int>(std::lround(s * 1000.0)); }

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

std::vector<Scenario> latency_scenarios(const Scenario& base,
                                        const std::vector<double>& latencies_s,
                                        std::vector<LatencyCase>* cases) {
  std::vector<Scenario> out;
  cases->clear();
  for (const double latency : latencies_s) {
    for (const bool on : {true, false}) {
      Scenario s = base;
      s.sensor.latency_s = latency;
      s.predictor.enabled = on;
      s.name = base.name + "_" + std::to_string(to_ms(latency)) + "ms_" + (on ? "on" : "off");
      s.validate();
      out.push_back(s);
      cases->push_back({latency, on});
    }
  }
  return out;
}

std::vector<ComparisonJob> latency_jobs(const std::vector<std::string>& controllers,
                                        std::size_t cases, std::uint64_t seed) {
  std::vector<ComparisonJob> jobs;
  for (const std::string& c : controllers) {
    for (std::size_t i = 0; i < cases; ++i) jobs.push_back({i, c, seed});
  }
  return jobs;
}

std::string latency_report(const std::vector<RunResult>& runs,
                           const std::vector<LatencyCase>& cases, const std::string& plot_note) {
  // (controller, latency ms, on) -> RMSE, in first-seen controller order.
  std::vector<std::string> controllers;
  std::map<std::string, std::map<int, std::pair<double, double>>> rmse;  // ms -> (on, off)
  std::map<std::string, int> crashed;
  for (std::size_t i = 0; i < runs.size() && !cases.empty(); ++i) {
    const RunResult& r = runs[i];
    const LatencyCase& c = cases[i % cases.size()];
    if (rmse.find(r.controller) == rmse.end()) controllers.push_back(r.controller);
    auto& per = rmse[r.controller];
    auto it = per.emplace(to_ms(c.latency_s), std::make_pair(std::nan(""), std::nan(""))).first;
    auto& slot = it->second;
    const double v = r.summary.crashed ? std::nan("") : r.summary.rmse.xyz;
    (c.compensated ? slot.first : slot.second) = v;
    crashed[r.controller] += r.summary.crashed ? 1 : 0;
  }
  std::ostringstream o;
  o << "\n## Odometry latency and the state predictor\n\n"
    << "The 2 m/s circle of radius 2 m (`circle_latency.yaml`, NEO, odometry at 100 Hz) at each "
       "odometry latency, with the state predictor (docs/simulator.md) on and off. RMSE over "
       "t >= metrics start [cm]; x = the same controller's RMSE at 0 ms with the predictor. The "
       "target: each MPC at 20 ms within 1.5x of its 0 ms figure with the predictor.\n\n"
    << "| controller | latency [ms] | RMSE on [cm] | x | RMSE off [cm] | x |\n"
    << "|---|---|---|---|---|---|\n";
  char buf[256];
  for (const std::string& c : controllers) {
    const auto& per = rmse[c];
    const auto zero = per.find(0);
    const double ref = zero != per.end() ? zero->second.first : std::nan("");
    for (const auto& [ms, v] : per) {
      std::snprintf(buf, sizeof(buf), "| %s | %d | %.2f | %.2f | %.2f | %.2f |\n", c.c_str(), ms,
                    100.0 * v.first, v.first / ref, 100.0 * v.second, v.second / ref);
      o << buf;
    }
    if (crashed[c] > 0) o << "\n" << c << ": " << crashed[c] << " run(s) crashed (RMSE nan).\n";
  }
  o << "\n" << plot_note << "\n";
  return o.str();
}

std::string latency_json(const std::vector<RunResult>& runs,
                         const std::vector<LatencyCase>& cases) {
  nlohmann::json j = nlohmann::json::array();
  for (std::size_t i = 0; i < runs.size() && !cases.empty(); ++i) {
    const RunResult& r = runs[i];
    const LatencyCase& c = cases[i % cases.size()];
    j.push_back({{"controller", r.controller},
                 {"scenario", r.scenario},
                 {"latency_ms", to_ms(c.latency_s)},
                 {"compensated", c.compensated},
                 {"rmse_m", num(r.summary.rmse.xyz)},
                 {"max_error_m", num(r.summary.max_error_m)},
                 {"crashed", r.summary.crashed}});
  }
  return j.dump(2);
}

}  // namespace mavmpc
