#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "data_files.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/core/output_files.hpp"
#include "mavmpc/experiment/comparison.hpp"
#include "mavmpc/experiment/controller_factory.hpp"
#include "mavmpc/experiment/fault_campaign.hpp"
#include "mavmpc/experiment/results_io.hpp"
#include "mavmpc/experiment/scenario.hpp"

namespace mavmpc::cli {
namespace {

namespace fs = std::filesystem;

struct CompareOptions {
  std::string out;
  std::string config_dir = "config/scenarios";
  std::string plot_script = "scripts/plot_compare.py";
  std::vector<std::string> controllers;
  int seeds = 10;
  int jobs = 0;
  bool quick = false;
  bool no_plots = false;
  bool faults = false;
  std::string faults_dir = "config/faults";
};

const std::vector<std::string> kExperiments = {"hover_no_wind", "hover_wind", "step_x",
                                               "step_x_large", "aggressive_wind"};

// Every output is written whole under a temporary name and renamed into place.
void write_text(const fs::path& path, const std::string& text) {
  write_file_atomically(path, text);
}

void write_run(const fs::path& dir, const RunResult& r) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw ConfigError(dir.string() + ": cannot create output directory: " + ec.message());
  AtomicFile log(dir / "log.csv");
  write_log_csv(log.stream(), r);
  log.commit();
  write_text(dir / "results.json", results_json(r) + "\n");
}

// What compare writes into --out; an earlier run's copies are removed before a new run starts,
// so the directory never holds a new results.json beside a stale report.md.
const std::vector<std::string> kCompareOutputs = {"report.md", "results.json",    "runs",
                                                  "plots",     "plots_meta.json", "plots.log"};
const std::vector<std::string> kFaultOutputs = {"faults.md", "faults.json", "runs"};

// A default path (not given on the command line) is looked up where the shipped files are.
std::string shipped_or_given(const std::string& value, const std::string& default_value) {
  return value == default_value ? find_shipped_file(value) : value;
}

// Runs the plot script; returns the note for the report.
std::string make_plots(const CompareOptions& o, const fs::path& out,
                       const std::vector<Scenario>& scenarios) {
  if (o.no_plots) return "Plots were not requested (--no-plots).";
  std::error_code exists_ec;
  if (!fs::exists(o.plot_script, exists_ec)) {
    return "Plots were skipped: the plot script " + o.plot_script + " was not found.";
  }
  if (!fs::exists("/usr/bin/python3")) {
    return "Plots were skipped: /usr/bin/python3 is not installed (apt-get install "
           "python3-matplotlib).";
  }
  std::string meta =
      "{\"thrust_min_n\": " + std::to_string(scenarios[0].vehicle.limits.thrust_min_n) +
      ", \"thrust_max_n\": " + std::to_string(scenarios[0].vehicle.limits.thrust_max_n) +
      ", \"metrics_start_s\": {";
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    meta += (i ? ", \"" : "\"") + scenarios[i].name +
            "\": " + std::to_string(scenarios[i].metrics_start_s);
  }
  write_text(out / "plots_meta.json", meta + "}}\n");
  const std::string cmd = "/usr/bin/python3 '" + o.plot_script + "' '" + out.string() + "' > '" +
                          (out / "plots.log").string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    return "Plots were skipped: the plot script failed (exit status " + std::to_string(rc) +
           "; matplotlib missing? see plots.log).";
  }
  std::vector<std::string> pngs;
  for (const auto& e : fs::directory_iterator(out / "plots")) {
    if (e.path().extension() == ".png") pngs.push_back(e.path().filename().string());
  }
  std::sort(pngs.begin(), pngs.end());
  std::string list;
  for (const std::string& p : pngs) list += "- ![" + p + "](plots/" + p + ")\n";
  return "PNG plots in plots/:\n\n" + list;
}

// `compare --faults`: every fault scenario for every controller, judged and tabulated.
void fault_campaign_command(const CompareOptions& o) {
  const OutputDirectoryLock lock(o.out, "mavmpc compare --faults");
  remove_outputs(lock.dir(), kFaultOutputs);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(o.faults_dir)) {
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw ConfigError(o.faults_dir + ": no fault scenario files (*.yaml)");
  std::vector<Scenario> scenarios;
  for (const fs::path& f : files) scenarios.push_back(load_scenario_file(f.string()));
  const std::vector<std::string> controllers =
      o.controllers.empty() ? controller_names() : o.controllers;
  const int threads =
      o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const std::vector<ComparisonJob> jobs = comparison_jobs(scenarios.size(), controllers, 1);

  const fs::path out(o.out);
  std::error_code ec;
  fs::create_directories(out / "runs", ec);
  if (ec) throw ConfigError(o.out + ": cannot create output directory: " + ec.message());
  std::fprintf(stderr,
               "mavmpc compare --faults: %zu runs (%zu scenarios x %zu controllers) on %d "
               "threads\n",
               jobs.size(), scenarios.size(), controllers.size(), threads);
  const std::vector<RunResult> runs =
      run_comparison(scenarios, jobs, threads, [](int done, int total, const RunResult& r) {
        std::fprintf(stderr, "\r[%3d/%3d] done %-26s %-5s      ", done, total, r.scenario.c_str(),
                     r.controller.c_str());
        std::fflush(stderr);
      });
  std::fprintf(stderr, "\n");

  std::vector<FaultRunAssessment> assessments;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunResult& r = runs[i];
    assessments.push_back(assess_fault_run(scenarios[jobs[i].scenario_index], r));
    write_run(out / "runs" / r.scenario / r.controller, r);
  }
  write_text(out / "faults.json", fault_campaign_json(assessments) + "\n");
  write_text(out / "faults.md", fault_campaign_markdown(scenarios, assessments));  // last

  int unexpected = 0;
  for (const FaultRunAssessment& a : assessments) {
    std::printf(
        "%-26s %-5s %-9s max error %8.3f m  recovery %s%s\n", a.scenario.c_str(),
        a.controller.c_str(), to_string(a.outcome), a.max_error_m,
        std::isfinite(a.recovery_time_s)
            ? (std::to_string(a.recovery_time_s).substr(0, 5) + " s").c_str()
            : "none   ",
        a.as_expected ? "" : ((a.known_issue ? "  " : "  NOT AS EXPECTED: ") + a.note).c_str());
    unexpected += a.as_expected || a.known_issue ? 0 : 1;
  }
  std::printf("table: %s\nresults: %s\n", (out / "faults.md").c_str(),
              (out / "faults.json").c_str());
  if (unexpected > 0) {
    std::printf("%d of %zu runs not as expected (see faults.md)\n", unexpected, assessments.size());
    set_exit_code(1);
  }
}

void compare_command(const CompareOptions& given) {
  CompareOptions o = given;
  o.config_dir = shipped_or_given(o.config_dir, CompareOptions().config_dir);
  o.faults_dir = shipped_or_given(o.faults_dir, CompareOptions().faults_dir);
  if (o.plot_script == CompareOptions().plot_script) {
    try {
      o.plot_script = find_shipped_file(o.plot_script);
    } catch (const ConfigError&) {
      // make_plots says in the report that the script was not found.
    }
  }
  if (o.faults) {
    fault_campaign_command(o);
    return;
  }
  const OutputDirectoryLock lock(o.out, "mavmpc compare");
  remove_outputs(lock.dir(), kCompareOutputs);
  std::vector<Scenario> scenarios;
  for (const std::string& name : kExperiments) {
    scenarios.push_back(load_scenario_file((fs::path(o.config_dir) / (name + ".yaml")).string()));
  }
  const std::vector<std::string> controllers =
      o.controllers.empty() ? controller_names() : o.controllers;
  const int seeds = o.quick ? 1 : o.seeds;
  const int threads =
      o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const std::vector<ComparisonJob> jobs = comparison_jobs(scenarios.size(), controllers, seeds);

  const fs::path out(o.out);
  std::error_code ec;
  fs::create_directories(out / "runs", ec);
  if (ec) throw ConfigError(o.out + ": cannot create output directory: " + ec.message());
  fs::create_directories(out / "plots", ec);

  std::fprintf(stderr,
               "mavmpc compare: %zu runs (%zu experiments x %zu controllers x %d seeds) "
               "on %d threads\n",
               jobs.size(), scenarios.size(), controllers.size(), seeds, threads);
  const std::vector<RunResult> runs =
      run_comparison(scenarios, jobs, threads, [](int done, int total, const RunResult& r) {
        std::fprintf(stderr, "\r[%3d/%3d] done %-16s %-5s seed %-3llu  (%d left)      ", done,
                     total, r.scenario.c_str(), r.controller.c_str(),
                     static_cast<unsigned long long>(r.seed), total - done);
        std::fflush(stderr);
      });
  std::fprintf(stderr, "\n");

  for (const RunResult& r : runs) {
    write_run(out / "runs" / r.scenario / r.controller / ("seed" + std::to_string(r.seed)), r);
  }
  const std::vector<ComparisonAggregate> aggregates = aggregate_runs(runs);
  write_text(out / "results.json", comparison_json(runs, aggregates) + "\n");
  // The computation table needs runs that do not share the cores: one per controller, alone.
  std::vector<RunResult> timing_runs;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    if (scenarios[i].name != "aggressive_wind") continue;
    for (const std::string& c : controllers) {
      std::fprintf(stderr, "timing %s alone on %s\n", c.c_str(), scenarios[i].name.c_str());
      timing_runs.push_back(run_comparison(scenarios, {{i, c, 1}}, 1).front());
    }
  }
  const std::string plots = make_plots(o, out, scenarios);
  // Last: a report.md is there only when everything it describes is.
  write_text(out / "report.md", comparison_report(aggregates, seeds, plots, timing_runs));

  int crashed = 0;
  for (const RunResult& r : runs) crashed += r.summary.crashed ? 1 : 0;
  std::printf("report: %s\nresults: %s\nlogs: %s\n", (out / "report.md").c_str(),
              (out / "results.json").c_str(), (out / "runs").c_str());
  std::printf("%s\n", plots.substr(0, plots.find('\n')).c_str());
  if (crashed > 0) {
    std::printf("%d of %zu runs crashed (see report.md)\n", crashed, runs.size());
    set_exit_code(1);
  }
}

}  // namespace

void add_compare_command(CLI::App& app) {
  auto opts = std::make_shared<CompareOptions>();
  CLI::App* c = app.add_subcommand(
      "compare",
      "Run the paper's experiment suite for every controller and write report.md, "
      "results.json, logs and plots");
  c->add_option("--out", opts->out, "Output directory")->required();
  c->add_option("--seeds", opts->seeds, "Seeds per experiment")->check(CLI::Range(1, 1000));
  c->add_flag("--quick", opts->quick, "One seed per experiment, for a fast look");
  c->add_option("--jobs", opts->jobs, "Worker threads (default: all cores)")
      ->check(CLI::Range(1, 256));
  c->add_option("--controllers", opts->controllers, "Controllers to compare (default: all)");
  c->add_option("--config-dir", opts->config_dir, "Folder with the experiment scenario files")
      ->check(CLI::ExistingDirectory);
  c->add_option("--plot-script", opts->plot_script, "The matplotlib script that draws the plots");
  c->add_flag("--no-plots", opts->no_plots, "Do not draw plots");
  c->add_flag("--faults", opts->faults,
              "Run the fault campaign instead (every scenario in --faults-dir for every "
              "controller) and write faults.md and faults.json");
  c->add_option("--faults-dir", opts->faults_dir, "Folder with the fault scenario files")
      ->check(CLI::ExistingDirectory);
  c->callback([opts]() { compare_command(*opts); });
}

}  // namespace mavmpc::cli
