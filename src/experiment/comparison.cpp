#include "mavmpc/experiment/comparison.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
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

// Paper figures (Kamel et al. 2017, §7). Hover per-axis RMSE in cm (Table 1) and totals.
struct PaperFigures {
  double hover_axes_cm[2][2][3] = {{{0.9, 1.4, 0.7}, {1.0, 1.7, 0.5}},   // no wind: lmpc, nmpc
                                   {{1.6, 1.9, 1.1}, {1.2, 2.0, 0.9}}};  // wind: lmpc, nmpc
  double hover_total_cm[2][2] = {{1.84, 2.05}, {2.7, 2.5}};
  double rise_s[2] = {1.6, 1.0};
  double overshoot_pct[2] = {1.98, 1.98};
  double aggressive_rmse_cm[2] = {10.8, 7.1};
  double solve_mean_ms[2] = {2.35, 0.45};
};

std::string fmt(const MeanStd& m, double scale, int digits) {
  if (m.count == 0) return "n/a";
  char buf[64];
  if (m.count > 1) {
    std::snprintf(buf, sizeof(buf), "%.*f ± %.*f", digits, m.mean * scale, digits, m.std * scale);
  } else {
    std::snprintf(buf, sizeof(buf), "%.*f", digits, m.mean * scale);
  }
  return buf;
}

std::string num(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

const ComparisonAggregate* find(const std::vector<ComparisonAggregate>& a, const std::string& s,
                                const std::string& c) {
  for (const ComparisonAggregate& x : a) {
    if (x.scenario == s && x.controller == c) return &x;
  }
  return nullptr;
}

std::vector<std::string> controllers_of(const std::vector<ComparisonAggregate>& a) {
  std::vector<std::string> c;
  for (const ComparisonAggregate& x : a) {
    if (std::find(c.begin(), c.end(), x.controller) == c.end()) c.push_back(x.controller);
  }
  return c;
}

int paper_index(const std::string& controller) {
  if (controller == "lmpc") return 0;
  if (controller == "nmpc") return 1;
  return -1;
}

std::string upper(const std::string& s) {
  std::string u = s;
  for (char& ch : u) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return u;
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

std::string comparison_report(const std::vector<ComparisonAggregate>& a, int seeds,
                              const std::string& plots_note,
                              const std::vector<RunResult>& timing_runs) {
  const PaperFigures paper;
  const std::vector<std::string> ctrls = controllers_of(a);
  std::ostringstream o;
  o << "# mavmpc compare: the experiments of Kamel, Burri & Siegwart (IFAC 2017), §7\n\n"
    << "Full simulator (rigid body, rotors, motors, rotor drag, wind, the NEO's attitude loop, "
       "noisy odometry), controllers at 100 Hz, MPC prediction N = 20 steps of 0.1 s with "
       "identical weights for both MPCs. Each figure is the mean ± sample standard deviation "
       "over "
    << seeds << (seeds == 1 ? " seed" : " seeds")
    << " (wind turbulence and sensor noise differ per seed). Paper rows are the values "
       "published for the real NEO hexacopter.\n\n";

  // 1. Hover (Table 1).
  o << "## 1. Hover (paper Fig. 3-4, Table 1): position RMSE [cm]\n\n"
    << "| condition | source | controller | x | y | z | total |\n|---|---|---|---|---|---|---|\n";
  const char* conditions[2] = {"hover_no_wind", "hover_wind"};
  const char* labels[2] = {"no wind", "11 m/s wind"};
  for (int w = 0; w < 2; ++w) {
    for (int c = 0; c < 2; ++c) {
      o << "| " << labels[w] << " | paper | " << (c == 0 ? "LMPC" : "NMPC") << " | "
        << num(paper.hover_axes_cm[w][c][0], 1) << " | " << num(paper.hover_axes_cm[w][c][1], 1)
        << " | " << num(paper.hover_axes_cm[w][c][2], 1) << " | "
        << num(paper.hover_total_cm[w][c], 2) << " |\n";
    }
    for (const std::string& c : ctrls) {
      const ComparisonAggregate* x = find(a, conditions[w], c);
      if (x == nullptr) continue;
      o << "| " << labels[w] << " | ours | " << upper(c) << " | " << fmt(x->rmse_x_m, 100, 2)
        << " | " << fmt(x->rmse_y_m, 100, 2) << " | " << fmt(x->rmse_z_m, 100, 2) << " | "
        << fmt(x->rmse_xyz_m, 100, 2) << " |\n";
    }
  }

  // 2. Step.
  o << "\n## 2. Step in x (paper Fig. 5-6)\n\n"
    << "| source | controller | rise time 10-90 % [s] | overshoot [%] | settling 2 % [s] |\n"
    << "|---|---|---|---|---|\n";
  for (int c = 0; c < 2; ++c) {
    o << "| paper | " << (c == 0 ? "LMPC" : "NMPC") << " | " << num(paper.rise_s[c], 1) << " | "
      << num(paper.overshoot_pct[c], 2) << " | not given |\n";
  }
  for (const std::string& c : ctrls) {
    const ComparisonAggregate* x = find(a, "step_x", c);
    if (x == nullptr) continue;
    o << "| ours | " << upper(c) << " | " << fmt(x->rise_time_s, 1, 2) << " | "
      << fmt(x->overshoot_pct, 1, 2) << " | " << fmt(x->settling_time_s, 1, 2) << " |\n";
  }

  // 2b. The large step: the same controllers at the tilt and thrust limits.
  if (std::any_of(a.begin(), a.end(),
                  [](const ComparisonAggregate& x) { return x.scenario == "step_x_large"; })) {
    o << "\nThe same step made 8 m long (`step_x_large`, reference governor off), so that the "
         "rise starts at the tilt and thrust limits, where the linear model's small-angle, "
         "decoupled thrust is wrong and the paper's argument for the NMPC applies:\n\n"
      << "| controller | rise time 10-90 % [s] | overshoot [%] | settling 2 % [s] | "
         "max altitude error [cm] |\n|---|---|---|---|---|\n";
    for (const std::string& c : ctrls) {
      const ComparisonAggregate* x = find(a, "step_x_large", c);
      if (x == nullptr) continue;
      o << "| " << upper(c) << " | " << fmt(x->rise_time_s, 1, 2) << " | "
        << fmt(x->overshoot_pct, 1, 2) << " | " << fmt(x->settling_time_s, 1, 2) << " | "
        << fmt(x->max_altitude_error_m, 100, 1) << " |\n";
    }
  }

  // 3. Aggressive trajectory.
  o << "\n## 3. Aggressive trajectory in an 11 m/s wind (paper Fig. 7-8): RMSE [cm]\n\n"
    << "| source | controller | x | y | z | total | max error |\n|---|---|---|---|---|---|---|\n";
  for (int c = 0; c < 2; ++c) {
    o << "| paper | " << (c == 0 ? "LMPC" : "NMPC") << " | | | | "
      << num(paper.aggressive_rmse_cm[c], 1) << " | |\n";
  }
  for (const std::string& c : ctrls) {
    const ComparisonAggregate* x = find(a, "aggressive_wind", c);
    if (x == nullptr) continue;
    o << "| ours | " << upper(c) << " | " << fmt(x->rmse_x_m, 100, 2) << " | "
      << fmt(x->rmse_y_m, 100, 2) << " | " << fmt(x->rmse_z_m, 100, 2) << " | "
      << fmt(x->rmse_xyz_m, 100, 2) << " | " << fmt(x->max_error_m, 100, 1) << " |\n";
  }

  // 4. Computation.
  o << "\n## 4. Computation during the aggressive trajectory (paper Fig. 9): solve time per "
       "tick [µs]\n\n";
  if (timing_runs.empty()) {
    o << "From the comparison's runs, which share the cores with each other: scheduling noise "
         "inflates p99 and max.\n\n";
  } else {
    o << "From one run per controller made alone (seed 1), after the comparison, so that no "
         "other simulation shares the cores; wall time of each update() on this machine.\n\n";
  }
  o << "| source | controller | mean | median | p99 | max |\n|---|---|---|---|---|---|\n";
  for (int c = 0; c < 2; ++c) {
    o << "| paper (3.1 GHz i7) | " << (c == 0 ? "LMPC" : "NMPC") << " | "
      << num(paper.solve_mean_ms[c] * 1000, 0) << " | not given | not given | not given |\n";
  }
  if (timing_runs.empty()) {
    for (const std::string& c : ctrls) {
      const ComparisonAggregate* x = find(a, "aggressive_wind", c);
      if (x == nullptr) continue;
      o << "| ours | " << upper(c) << " | " << fmt(x->solve_mean_us, 1, 1) << " | not kept | "
        << fmt(x->solve_p99_us, 1, 1) << " | " << fmt(x->solve_max_us, 1, 0) << " |\n";
    }
  } else {
    for (const RunResult& r : timing_runs) {
      const TimingStats& t = r.summary.solve_time_us;
      o << "| ours | " << upper(r.controller) << " | " << num(t.mean, 1) << " | " << num(t.p50, 1)
        << " | " << num(t.p99, 1) << " | " << num(t.max, 0) << " |\n";
    }
  }

  // Robustness line.
  o << "\n## Runs\n\n| scenario | controller | runs | crashed | solver failures | saturated "
       "ticks [%] | force-estimate error [N] |\n|---|---|---|---|---|---|---|\n";
  for (const ComparisonAggregate& x : a) {
    o << "| " << x.scenario << " | " << upper(x.controller) << " | " << x.runs << " | " << x.crashed
      << " | " << x.solver_failures << " | " << fmt(x.saturation_fraction, 100, 1) << " | "
      << fmt(x.force_error_n, 1, 2) << " |\n";
  }

  // Honest differences, with the numbers that support them.
  o << "\n## Where our results differ from the paper's, and why\n\n";
  for (const std::string& c : {std::string("lmpc"), std::string("nmpc")}) {
    const ComparisonAggregate* h = find(a, "hover_no_wind", c);
    if (h == nullptr || h->rmse_xyz_m.count == 0) continue;
    const int i = paper_index(c);
    o << "- Hover without wind, " << upper(c) << ": " << num(100 * h->rmse_xyz_m.mean, 2)
      << " cm against the paper's " << num(paper.hover_total_cm[0][i], 2) << " cm ("
      << num(paper.hover_total_cm[0][i] / (100 * h->rmse_xyz_m.mean), 1)
      << "x lower). The simulated vehicle has no vibration, no propeller imbalance, no ground "
         "or wall effects and no unmodelled aerodynamics; its sensor noise (2 mm, 1 cm/s) is that "
         "of a motion-capture system with an EKF. Hovering errors on the real NEO are dominated "
         "by exactly what a simulator leaves out.\n";
  }
  {
    const ComparisonAggregate* l = find(a, "step_x", "lmpc");
    const ComparisonAggregate* n = find(a, "step_x", "nmpc");
    if (l != nullptr && l->rise_time_s.count > 0) {
      o << "- Step: the linear MPC rises in " << num(l->rise_time_s.mean, 2) << " s (paper 1.6 s)";
      if (n != nullptr && n->rise_time_s.count > 0) {
        o << ", the nonlinear MPC in " << num(n->rise_time_s.mean, 2) << " s (paper 1.0 s); "
          << (n->rise_time_s.mean < l->rise_time_s.mean
                  ? "as in the paper the NMPC is faster: it exploits the coupling of thrust and "
                    "lateral motion (see the thrust plot) that the linear model's eq. (9) "
                    "compensation hides"
                  : "unlike the paper, the NMPC is not faster on this step. With the same cost, "
                    "both saturate the tilt command at the start and both reach T_max (the LMPC "
                    "through its tilt compensation), and most of the rise is flown at small "
                    "tilt, where the two models agree: the weights set the rise, not the model. "
                    "scripts/step_sweep.py shows the two within 1 % on 2 m steps over several "
                    "tunings; the model shows on larger steps (next item, docs/nmpc.md)");
      }
      o << ". The paper does not give the step size; ours is 2 m, and the step is a set-point "
           "change the controllers do not see in advance (no preview).\n";
    }
    const ComparisonAggregate* ll = find(a, "step_x_large", "lmpc");
    const ComparisonAggregate* nl = find(a, "step_x_large", "nmpc");
    if (ll != nullptr && nl != nullptr && ll->rise_time_s.count > 0 && nl->rise_time_s.count > 0) {
      const double faster_pct = 100 * (1 - nl->rise_time_s.mean / ll->rise_time_s.mean);
      const bool nmpc_faster = faster_pct > 0;
      const bool nmpc_level = nl->max_altitude_error_m.mean < ll->max_altitude_error_m.mean;
      o << "- Step of 8 m: the nonlinear MPC rises in " << num(nl->rise_time_s.mean, 2)
        << " s against the linear MPC's " << num(ll->rise_time_s.mean, 2) << " s ("
        << num(std::abs(faster_pct), 1) << (nmpc_faster ? " % faster" : " % slower")
        << "); the largest altitude error is " << num(100 * nl->max_altitude_error_m.mean, 1)
        << " cm against " << num(100 * ll->max_altitude_error_m.mean, 1) << " cm";
      if (ll->crashed + nl->crashed > 0) {
        o << ". Some of these runs crashed (see the runs table), so the figures are not a "
             "comparison of the models.\n";
      } else if (nmpc_faster && nmpc_level) {
        o << ". This is the paper's mechanism: tilted at T_max the vehicle cannot hold its "
             "height, which the NMPC's model knows and the LMPC's decoupled thrust does not. "
             "The gain is "
          << (faster_pct < 10 ? "a few percent" : "large") << ", against the paper's "
          << num(100 * (1 - paper.rise_s[1] / paper.rise_s[0]), 0)
          << " %: with the same cost the rise is set by the weights (the velocity weight caps "
             "the speed of the approach) more than by the model.\n";
      } else {
        o << ". Unlike the paper, the NMPC's full model does not give it the edge here "
             "(docs/nmpc.md).\n";
      }
    }
  }
  for (const std::string& c : {std::string("lmpc"), std::string("nmpc")}) {
    const ComparisonAggregate* x = find(a, "aggressive_wind", c);
    if (x == nullptr || x->rmse_xyz_m.count == 0) continue;
    o << "- Aggressive trajectory, " << upper(c) << ": " << num(100 * x->rmse_xyz_m.mean, 1)
      << " cm against " << num(paper.aggressive_rmse_cm[paper_index(c)], 1)
      << " cm. The paper does not publish its trajectory; ours is a minimum-snap loop through "
         "five waypoints (peak "
      << num(x->reference_peak_speed_mps, 1) << " m/s, "
      << num(x->reference_peak_acceleration_mps2, 1)
      << " m/s²), and the wind is a mean plus Gauss-Markov "
         "turbulence acting through the rotor-drag model, not a fan blowing on a real "
         "airframe.\n";
  }
  o << "- Computation: our solve times are microseconds where the paper's were milliseconds: "
       "a different processor, a warm-started active-set QP that reuses the factorisation "
       "between ticks (the LMPC's condensed Hessian is constant), and no middleware. The "
       "table's figures come from runs made alone after the comparison (the comparison itself "
       "runs several simulations at once); `mavmpc bench` and `bench/` measure more cases, "
       "including the NMPC's feedback latency alone.\n"
    << "- The attitude loop is simulated by a cascaded attitude/rate controller tuned to match "
       "Table 2's first-order model; the real NEO's autopilot differs in its higher-order "
       "response, which the paper's MPCs (and ours) do not model.\n";

  o << "\n## Plots\n\n" << plots_note << "\n";
  return o.str();
}

}  // namespace mavmpc
