// The paper's comparison end to end on one seed and shortened runs: every table cell is a
// number, the JSON has runs and aggregates, and the orderings the physics makes robust hold.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/experiment/comparison.hpp"
#include "mavmpc/experiment/controller_factory.hpp"

namespace mavmpc {
namespace {

const std::string kScenarios = std::string(MAVMPC_SOURCE_DIR) + "/config/scenarios/";

std::vector<Scenario> shortened_experiments() {
  std::vector<Scenario> s;
  for (const char* name :
       {"hover_no_wind", "hover_wind", "step_x", "step_x_large", "aggressive_wind"}) {
    Scenario x = load_scenario_file(kScenarios + name + ".yaml");
    if (x.name.rfind("hover", 0) == 0) {
      x.duration_s = 8.0;
      x.metrics_start_s = 3.0;
    } else if (x.name.rfind("step_x", 0) == 0) {
      x.duration_s = 8.0;
    }
    s.push_back(x);
  }
  return s;
}

const ComparisonAggregate& find(const std::vector<ComparisonAggregate>& a, const std::string& s,
                                const std::string& c) {
  for (const ComparisonAggregate& x : a) {
    if (x.scenario == s && x.controller == c) return x;
  }
  throw std::runtime_error("no aggregate for " + s + "/" + c);
}

TEST(Comparison, MeanStdOverSeeds) {
  const MeanStd m = mean_std({1.0, 2.0, 3.0, std::nan("")});
  EXPECT_DOUBLE_EQ(m.mean, 2.0);
  EXPECT_DOUBLE_EQ(m.std, 1.0);
  EXPECT_EQ(m.count, 3);
  EXPECT_EQ(m.missing, 1);
  EXPECT_EQ(mean_std({4.0}).std, 0.0);
  EXPECT_TRUE(std::isnan(mean_std({}).mean));
}

TEST(Comparison, OneSeedOfEveryExperimentForEveryController) {
  const std::vector<Scenario> scenarios = shortened_experiments();
  const std::vector<std::string> controllers = controller_names();
  const auto jobs = comparison_jobs(scenarios.size(), controllers, 1);
  ASSERT_EQ(jobs.size(), scenarios.size() * controllers.size());
  int calls = 0;
  const std::vector<RunResult> runs =
      run_comparison(scenarios, jobs, 2, [&](int done, int total, const RunResult&) {
        ++calls;
        EXPECT_LE(done, total);
      });
  EXPECT_EQ(calls, static_cast<int>(jobs.size()));
  ASSERT_EQ(runs.size(), jobs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(runs[i].controller, jobs[i].controller);  // job order kept across threads
    EXPECT_EQ(runs[i].scenario, scenarios[jobs[i].scenario_index].name);
    EXPECT_FALSE(runs[i].summary.crashed) << runs[i].scenario << " " << runs[i].controller;
  }

  const std::vector<ComparisonAggregate> agg = aggregate_runs(runs);
  ASSERT_EQ(agg.size(), runs.size());
  for (const ComparisonAggregate& a : agg) {
    for (const MeanStd* m : {&a.rmse_x_m, &a.rmse_y_m, &a.rmse_z_m, &a.rmse_xyz_m, &a.max_error_m,
                             &a.solve_mean_us, &a.solve_p99_us}) {
      EXPECT_TRUE(std::isfinite(m->mean)) << a.scenario << " " << a.controller;
    }
    if (a.scenario.rfind("step_x", 0) == 0) {
      EXPECT_TRUE(std::isfinite(a.rise_time_s.mean)) << a.controller;
      EXPECT_TRUE(std::isfinite(a.overshoot_pct.mean)) << a.controller;
      EXPECT_TRUE(std::isfinite(a.settling_time_s.mean)) << a.controller;
    }
  }

  // The MPCs hover below 5 cm without wind.
  for (const char* c : {"lmpc", "nmpc"}) {
    if (std::find(controllers.begin(), controllers.end(), c) == controllers.end()) continue;
    EXPECT_LT(find(agg, "hover_no_wind", c).rmse_xyz_m.mean, 0.05) << c;
  }
  // The paper's NMPC rises faster than its LMPC on the step (1.0 s vs 1.6 s). On the 2 m step
  // both rise within 1 % of each other with identical weights (docs/nmpc.md), so there only
  // "both rise" is asserted. On the 8 m step, which starts at the tilt and thrust limits, the
  // NMPC is robustly faster (2 %, the spread over seeds is 0.1 %) and keeps its height.
  for (const char* c : {"lmpc", "nmpc"}) {
    ASSERT_NE(std::find(controllers.begin(), controllers.end(), c), controllers.end()) << c;
    EXPECT_LT(find(agg, "step_x", c).rise_time_s.mean, 2.5) << c;
  }
  const ComparisonAggregate& large_l = find(agg, "step_x_large", "lmpc");
  const ComparisonAggregate& large_n = find(agg, "step_x_large", "nmpc");
  EXPECT_LT(large_n.rise_time_s.mean, 0.99 * large_l.rise_time_s.mean);
  EXPECT_LT(large_n.max_altitude_error_m.mean, 0.5 * large_l.max_altitude_error_m.mean);

  std::vector<RunResult> timing;
  for (const RunResult& r : runs) {
    if (r.scenario == "aggressive_wind") timing.push_back(r);
  }
  const std::string report = comparison_report(agg, 1, "Plots were not requested.", timing);
  EXPECT_THAT(report, ::testing::HasSubstr("made alone"));
  for (const char* bad : {"nan", "inf", "n/a"}) {
    EXPECT_EQ(report.find(bad), std::string::npos) << bad;
  }
  for (const char* heading : {"## 1. Hover", "## 2. Step", "step_x_large", "## 3. Aggressive",
                              "## 4. Computation", "Where our results differ", "Step of 8 m"}) {
    EXPECT_THAT(report, ::testing::HasSubstr(heading));
  }
  const nlohmann::json j = nlohmann::json::parse(comparison_json(runs, agg));
  ASSERT_EQ(j["runs"].size(), runs.size());
  ASSERT_EQ(j["aggregates"].size(), agg.size());
  for (const auto& r : j["runs"]) {
    for (const char* k :
         {"controller", "scenario", "rmse_m", "max_error_m", "max_altitude_error_m", "step",
          "solve_time_us", "saturation_fraction", "solver_failures", "crashed", "duration_s"}) {
      EXPECT_TRUE(r.contains(k)) << k;
    }
  }
  EXPECT_TRUE(j["aggregates"][0]["rmse_m"]["xyz"]["mean"].is_number());
  for (const auto& x : j["aggregates"]) {
    EXPECT_TRUE(x["max_altitude_error_m"]["mean"].is_number()) << x["scenario"];
  }
}

TEST(Comparison, UnknownControllerFailsBeforeAnyRun) {
  const std::vector<Scenario> scenarios = shortened_experiments();
  int calls = 0;
  EXPECT_THROW(run_comparison(scenarios, comparison_jobs(1, {"pid", "mpcc"}, 1), 2,
                              [&](int, int, const RunResult&) { ++calls; }),
               ConfigError);
  EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace mavmpc
