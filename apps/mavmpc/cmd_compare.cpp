#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "data_files.hpp"
#include "docs_block.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/core/output_files.hpp"
#include "mavmpc/experiment/comparison.hpp"
#include "mavmpc/experiment/controller_factory.hpp"
#include "mavmpc/experiment/fault_campaign.hpp"
#include "mavmpc/experiment/latency_experiment.hpp"
#include "mavmpc/experiment/results_io.hpp"
#include "mavmpc/experiment/results_page.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "mavmpc/experiment/sweeps.hpp"

namespace mavmpc::cli {
namespace {

namespace fs = std::filesystem;

struct CompareOptions {
  std::string out;
  std::string config_dir = "config/scenarios";
  std::string plot_script = "scripts/plot_compare.py";
  std::string sweep_plot_script = "scripts/plot_sweeps.py";
  std::vector<std::string> controllers;
  int seeds = 10;
  int jobs = 0;
  bool quick = false;
  bool no_plots = false;
  bool faults = false;
  std::string faults_dir = "config/faults";
  bool sweep_only = false;        ///< only the aggressiveness sweep
  bool no_sweeps = false;         ///< only the paper's experiments
  std::string keep_logs = "one";  ///< "one": log.csv of seed 1 per case; "all": every seed
  bool no_latency = false;
  std::string latency_plot_script = "scripts/plot_latency.py";
  std::vector<std::string> docs;  ///< Markdown files whose compare blocks this run regenerates
  bool realism = false;  ///< every scenario with the realism profile (with_realism_profile)
};

// A scenario file of the comparison, with the realism profile when --realism asks for it.
Scenario load_experiment(const CompareOptions& o, const fs::path& file) {
  const Scenario s = load_scenario_file(file.string());
  return o.realism ? with_realism_profile(s) : s;
}

// The blocks of a --docs file this run regenerates: compare:results and compare:sweeps, or with
// --realism compare:realism. Throws ConfigError when the file holds none of them, or one the
// run does not make.
std::vector<std::string> docs_blocks_of(const CompareOptions& o, const std::string& doc) {
  std::vector<std::string> mine;
  for (const std::string& name : docs_block_names(doc)) {
    if (name.rfind("compare:", 0) != 0) continue;  // another command's (bench:)
    const bool realism_block = name == "compare:realism";
    if (realism_block != o.realism) continue;  // the other kind of run's
    if (name == "compare:sweeps" && o.no_sweeps) {
      throw ConfigError("--docs " + doc +
                        ": its compare:sweeps block needs the sweeps: not "
                        "--no-sweeps");
    }
    if (name != "compare:sweeps" && o.sweep_only) {
      throw ConfigError("--docs " + doc + ": its " + name +
                        " block needs the paper's experiments: not --sweep-only");
    }
    mine.push_back(name);
  }
  if (mine.empty()) {
    throw ConfigError("--docs " + doc + ": holds no block this run makes (" +
                      (o.realism ? "compare:realism" : "compare:results or compare:sweeps") + ")");
  }
  return mine;
}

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
const std::vector<std::string> kCompareOutputs = {
    "report.md", "results.json", "latency.json", "runs", "plots", "plots_meta.json", "plots.log"};
const std::vector<std::string> kFaultOutputs = {"faults.md", "faults.json", "runs"};

// The controllers to compare (all when none is given); an unknown name is refused before
// anything runs or is written.
std::vector<std::string> checked_controllers(const std::vector<std::string>& given) {
  const std::vector<std::string> known = controller_names();
  if (given.empty()) return known;
  for (const std::string& name : given) {
    if (std::find(known.begin(), known.end(), name) != known.end()) continue;
    std::string allowed;
    for (const std::string& k : known) allowed += (allowed.empty() ? "" : ", ") + k;
    throw ConfigError("--controllers: unknown controller '" + name + "': allowed: " + allowed);
  }
  return given;
}

// A default path (not given on the command line) is looked up where the shipped files are.
std::string shipped_or_given(const std::string& value, const std::string& default_value) {
  return value == default_value ? find_shipped_file(value) : value;
}

// The hover plots (paper Fig. 3-4) show every seed: when a seed's full log is not kept, the
// columns they need are, in log.csv's format, so the figures do not depend on --keep-logs.
const std::vector<std::string> kAllSeedPlotScenarios = {"hover_no_wind", "hover_wind"};

void write_hover_xy_csv(const fs::path& path, const RunResult& run) {
  AtomicFile file(path);
  std::ostream& f = file.stream();
  f << "time_s,x_m,y_m,ref_x_m,ref_y_m,wind_x_mps,wind_y_mps,wind_z_mps\n";
  f << std::fixed;
  for (const TickRecord& t : run.ticks) {
    f << std::setprecision(4) << t.time_s << std::setprecision(6) << ',' << t.truth.position_m.x()
      << ',' << t.truth.position_m.y() << ',' << t.reference.position_m.x() << ','
      << t.reference.position_m.y() << std::setprecision(4) << ',' << t.wind_mps.x() << ','
      << t.wind_mps.y() << ',' << t.wind_mps.z() << '\n';
  }
  file.commit();
}

// runs/<scenario>/<controller>/seed<k>/: results.json always, log.csv for seed 1 (every seed
// with --keep-logs all).
void write_run_files(const fs::path& out, const std::vector<RunResult>& runs, bool keep_all) {
  std::error_code ec;
  for (const RunResult& r : runs) {
    const fs::path dir =
        out / "runs" / r.scenario / r.controller / ("seed" + std::to_string(r.seed));
    fs::create_directories(dir, ec);
    if (ec) throw ConfigError(dir.string() + ": cannot create directory: " + ec.message());
    if (keep_all || r.seed == 1) {
      AtomicFile log(dir / "log.csv");
      write_log_csv(log.stream(), r);
      log.commit();
    } else if (std::find(kAllSeedPlotScenarios.begin(), kAllSeedPlotScenarios.end(), r.scenario) !=
               kAllSeedPlotScenarios.end()) {
      write_hover_xy_csv(dir / "xy.csv", r);
    }
    write_text(dir / "results.json", results_json(r) + "\n");
  }
}

int run_script(const std::string& script, const fs::path& out) {
  const std::string cmd = "/usr/bin/python3 '" + script + "' '" + out.string() + "' >> '" +
                          (out / "plots.log").string() + "' 2>&1";
  return std::system(cmd.c_str());
}

// Runs the plot scripts (the paper's figures when there are paper runs, the sweeps' when there
// are sweeps); returns what happened, for the report, and sets *sweep_plots when the sweeps'
// plots were drawn.
PlotsFindings make_plots(const CompareOptions& o, const fs::path& out,
                         const std::vector<Scenario>& scenarios, bool sweeps, bool* sweep_plots) {
  using Status = PlotsFindings::Status;
  *sweep_plots = false;
  PlotsFindings p;
  p.script = o.plot_script;
  if (o.no_plots) return p;
  std::error_code exists_ec;
  if (!fs::exists(o.plot_script, exists_ec)) {
    p.status = Status::kScriptMissing;
    return p;
  }
  if (!fs::exists("/usr/bin/python3")) {
    p.status = Status::kNoPython;
    return p;
  }
  fs::remove(out / "plots.log");
  if (sweeps && fs::exists(o.sweep_plot_script)) {
    *sweep_plots = run_script(o.sweep_plot_script, out) == 0;
  }
  if (scenarios.empty()) {
    p.status = *sweep_plots ? Status::kSweepPlotsDrawn : Status::kSweepPlotsFailed;
    p.script = o.sweep_plot_script;
    return p;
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
  const int rc = run_script(o.plot_script, out);
  if (rc != 0) {
    p.status = Status::kScriptFailed;
    p.exit_status = rc;
    return p;
  }
  for (const auto& e : fs::directory_iterator(out / "plots")) {
    const std::string name = e.path().filename().string();
    // The sweeps' plots (sweep_*.png) are linked from their own sections.
    if (e.path().extension() == ".png" && name.rfind("sweep_", 0) != 0) p.pngs.push_back(name);
  }
  std::sort(p.pngs.begin(), p.pngs.end());
  p.status = Status::kDrawn;
  return p;
}

// The latency experiment (latency_experiment.hpp): circle_latency.yaml at 0, 20 and 40 ms of
// odometry latency with the predictor on and off; writes latency.json and returns the findings
// of its report section.
LatencyFindings latency_experiment(const CompareOptions& o, const fs::path& out,
                                   const std::vector<std::string>& controllers, int threads) {
  const fs::path file = fs::path(o.config_dir) / "circle_latency.yaml";
  LatencyFindings f;
  f.scenario_file = file.string();
  f.plot_script = o.latency_plot_script;
  if (!fs::exists(file)) {
    f.skipped = true;
    return f;
  }
  std::vector<LatencyCase> cases;
  const std::vector<Scenario> scenarios =
      latency_scenarios(load_experiment(o, file), {0.0, 0.02, 0.04}, &cases);
  const std::vector<ComparisonJob> jobs = latency_jobs(controllers, cases.size(), 1);
  std::fprintf(stderr, "latency experiment: %zu runs\n", jobs.size());
  const std::vector<RunResult> runs = run_comparison(scenarios, jobs, threads);
  write_text(out / "latency.json", latency_json(runs, cases) + "\n");
  LatencyFindings found = latency_findings(runs, cases);
  found.scenario_file = f.scenario_file;
  found.plot_script = f.plot_script;
  if (!o.no_plots) {
    const std::string cmd = "/usr/bin/python3 '" + o.latency_plot_script + "' '" + out.string() +
                            "' >> '" + (out / "plots.log").string() + "' 2>&1";
    found.plot = fs::exists(o.latency_plot_script) && std::system(cmd.c_str()) == 0
                     ? LatencyFindings::Plot::kDrawn
                     : LatencyFindings::Plot::kFailed;
  }
  return found;
}

// `compare --faults`: every fault scenario for every controller, judged and tabulated.
void fault_campaign_command(const CompareOptions& o) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(o.faults_dir)) {
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw ConfigError(o.faults_dir + ": no fault scenario files (*.yaml)");
  std::vector<Scenario> scenarios;
  for (const fs::path& f : files) scenarios.push_back(load_scenario_file(f.string()));
  const std::vector<std::string> controllers = checked_controllers(o.controllers);
  const int threads =
      o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const std::vector<ComparisonJob> jobs = comparison_jobs(scenarios.size(), controllers, 1);

  // Everything is checked before --out is touched: a refused campaign leaves nothing there.
  const OutputDirectoryLock lock(o.out, "mavmpc compare --faults");
  remove_outputs(lock.dir(), kFaultOutputs);
  const fs::path out(o.out);
  create_output_directory(out / "runs", "mavmpc compare --faults");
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
  const FaultCampaignFindings findings = fault_campaign_findings(scenarios, assessments);
  nlohmann::json results = nlohmann::json::parse(fault_campaign_json(assessments));
  results["findings"]["faults"] = nlohmann::json::parse(fault_campaign_findings_json(findings));
  write_text(out / "faults.json", results.dump(2) + "\n");
  write_text(out / "faults.md", fault_campaign_markdown(findings));  // last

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

// The sweeps (docs/sweeps.md): the aggressiveness sweep, and unless --sweep-only the step sweep
// and the weight ablation, on the shipped scenarios of --config-dir.
SweepResults run_sweeps(const CompareOptions& o, const std::vector<std::string>& controllers,
                        int seeds, int threads) {
  auto load = [&](const std::string& name) {
    return load_experiment(o, fs::path(o.config_dir) / (name + ".yaml"));
  };
  const Scenario aggressive = load("aggressive_wind");
  std::vector<SweepPoint> points =
      aggressiveness_sweep(aggressive, default_sweep_peak_accelerations(o.quick), controllers);
  if (!o.sweep_only) {
    const Scenario step = load("step_x");
    for (SweepPoint& p : step_sweep(step, default_step_sizes(o.quick), controllers)) {
      points.push_back(std::move(p));
    }
    const bool mpcs = std::count(controllers.begin(), controllers.end(), "lmpc") +
                          std::count(controllers.begin(), controllers.end(), "nmpc") ==
                      2;
    if (mpcs) {
      for (SweepPoint& p : ablation({step, aggressive, load("hover_wind")})) {
        points.push_back(std::move(p));
      }
    }
  }
  std::size_t total = 0;
  for (const SweepPoint& p : points)
    total += p.controllers.size() * static_cast<std::size_t>(seeds);
  std::fprintf(stderr, "mavmpc compare: sweeps, %zu runs (%zu points) on %d threads\n", total,
               points.size(), threads);
  SweepResults r =
      run_sweep(points, seeds, threads, [](int done, int total_runs, const RunResult& run) {
        std::fprintf(stderr, "\r[%3d/%3d] done %-32s %-5s seed %-3llu      ", done, total_runs,
                     run.scenario.c_str(), run.controller.c_str(),
                     static_cast<unsigned long long>(run.seed));
        std::fflush(stderr);
      });
  std::fprintf(stderr, "\n");
  return r;
}

// The command that regenerates the docs' block, as the block names it.
std::string docs_command(const CompareOptions& o, int seeds) {
  std::string c = "mavmpc compare --out " + o.out;
  if (o.quick) {
    c += " --quick";
  } else if (seeds != CompareOptions().seeds) {
    c += " --seeds " + std::to_string(seeds);
  }
  if (o.no_sweeps) c += " --no-sweeps";
  if (o.no_latency) c += " --no-latency";
  if (o.no_plots) c += " --no-plots";
  if (o.realism) c += " --realism";
  for (const std::string& name : o.controllers) c += " --controllers " + name;
  for (const std::string& doc : o.docs) c += " --docs " + doc;
  return c;
}

void compare_command(const CompareOptions& given) {
  const DocsStampClock clock;
  CompareOptions o = given;
  o.config_dir = shipped_or_given(o.config_dir, CompareOptions().config_dir);
  o.faults_dir = shipped_or_given(o.faults_dir, CompareOptions().faults_dir);
  // The plot scripts too; a missing one is said in the report (make_plots), not an error.
  for (auto [value, default_value] :
       {std::pair{&o.plot_script, CompareOptions().plot_script},
        std::pair{&o.sweep_plot_script, CompareOptions().sweep_plot_script},
        std::pair{&o.latency_plot_script, CompareOptions().latency_plot_script}}) {
    if (*value != default_value) continue;
    try {
      *value = find_shipped_file(*value);
    } catch (const ConfigError&) {
    }
  }
  if (o.faults) {
    // The campaign flies its own scenarios as they are and writes faults.md: neither option
    // would change anything, so neither is taken silently.
    if (!o.docs.empty()) throw ConfigError("--docs: not with --faults (it writes faults.md)");
    if (o.realism) throw ConfigError("--realism: not with --faults (the fault scenarios' own)");
    fault_campaign_command(o);
    return;
  }
  if (o.keep_logs != "one" && o.keep_logs != "all") {
    throw ConfigError("--keep-logs = '" + o.keep_logs + "': allowed: one, all");
  }
  if (o.sweep_only && o.no_sweeps) {
    throw ConfigError("--sweep-only and --no-sweeps exclude each other");
  }
  if (!o.docs.empty()) {
    // Checked before anything runs: a long run must not end on a file it cannot update.
    for (const std::string& doc : o.docs) {
      for (const std::string& name : docs_blocks_of(o, doc)) check_docs_block(doc, name);
    }
  }
  const bool keep_all = o.keep_logs == "all";
  std::vector<Scenario> scenarios;
  if (!o.sweep_only) {
    for (const std::string& name : kExperiments) {
      scenarios.push_back(load_experiment(o, fs::path(o.config_dir) / (name + ".yaml")));
    }
  }
  const std::vector<std::string> controllers = checked_controllers(o.controllers);
  const int seeds = o.quick ? 1 : o.seeds;
  const int threads =
      o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const std::vector<ComparisonJob> jobs = comparison_jobs(scenarios.size(), controllers, seeds);

  // Everything is checked before --out is touched: a refused comparison leaves nothing there.
  const OutputDirectoryLock lock(o.out, "mavmpc compare");
  remove_outputs(lock.dir(), kCompareOutputs);
  const fs::path out(o.out);
  create_output_directory(out / "runs", "mavmpc compare");
  if (!o.no_plots) create_output_directory(out / "plots", "mavmpc compare");

  std::vector<RunResult> runs;
  if (!jobs.empty()) {
    std::fprintf(stderr,
                 "mavmpc compare: %zu runs (%zu experiments x %zu controllers x %d seeds) "
                 "on %d threads\n",
                 jobs.size(), scenarios.size(), controllers.size(), seeds, threads);
    runs = run_comparison(scenarios, jobs, threads, [](int done, int total, const RunResult& r) {
      std::fprintf(stderr, "\r[%3d/%3d] done %-16s %-5s seed %-3llu  (%d left)      ", done, total,
                   r.scenario.c_str(), r.controller.c_str(),
                   static_cast<unsigned long long>(r.seed), total - done);
      std::fflush(stderr);
    });
    std::fprintf(stderr, "\n");
  }
  write_run_files(out, runs, keep_all);
  const std::vector<ComparisonAggregate> aggregates = aggregate_runs(runs);

  const bool sweeps = !o.no_sweeps;
  SweepResults sweep;
  if (sweeps) {
    sweep = run_sweeps(o, controllers, seeds, threads);
    write_run_files(out, sweep.runs, keep_all);
  }
  nlohmann::json results = nlohmann::json::parse(comparison_json(runs, aggregates));
  if (sweeps) {
    for (const RunResult& r : sweep.runs) {
      results["runs"].push_back(nlohmann::json::parse(results_json(r, -1)));
    }
    results["sweeps"] = nlohmann::json::parse(sweeps_json(sweep, aggregates));
  }
  write_text(out / "results.json", results.dump(2) + "\n");

  // The computation table needs runs that do not share the cores: one per controller, alone.
  std::vector<RunResult> timing_runs;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    if (scenarios[i].name != "aggressive_wind") continue;
    for (const std::string& c : controllers) {
      std::fprintf(stderr, "timing %s alone on %s\n", c.c_str(), scenarios[i].name.c_str());
      timing_runs.push_back(run_comparison(scenarios, {{i, c, 1}}, 1).front());
    }
  }
  bool sweep_plots = false;
  const std::string plots = plots_note(make_plots(o, out, scenarios, sweeps, &sweep_plots));
  const std::string sweep_sections =
      sweeps ? sweeps_report(sweep, aggregates, sweep_plots) : std::string();
  std::string report;
  if (o.sweep_only) {
    report = sweep_only_report(sweep_sections, plots);
  } else {
    const ComparisonFindings findings = comparison_findings(aggregates, seeds, timing_runs);
    results["findings"]["comparison"] = nlohmann::json::parse(comparison_findings_json(findings));
    // The sweeps' sections go after the paper's experiments and their discussion, before the
    // list of plots, leaving the paper's sections as they are.
    report = comparison_report(findings, plots, sweep_sections);
    if (!o.no_latency) {
      const LatencyFindings latency = latency_experiment(o, out, controllers, threads);
      results["findings"]["latency"] = nlohmann::json::parse(latency_findings_json(latency));
      report += latency_report(latency);
    }
    // results.json again, now with the findings the report is made of (the plot scripts read
    // the first one).
    write_text(out / "results.json", results.dump(2) + "\n");
  }
  // Last: a report.md is there only when everything it describes is.
  write_text(out / "report.md", report);
  if (!o.docs.empty()) {
    ResultsPageStamp stamp = clock.stamp(docs_command(o, seeds));
    stamp.seeds = seeds;
    stamp.realism = o.realism;
    const std::string text = results.dump();
    for (const std::string& doc : o.docs) {
      for (const std::string& name : docs_blocks_of(o, doc)) {
        write_docs_block(doc, name,
                         name == "compare:sweeps" ? sweeps_page_data(text, stamp)
                                                  : results_page_data(text, stamp));
      }
    }
  }

  int crashed = 0;
  for (const RunResult& r : runs) crashed += r.summary.crashed ? 1 : 0;
  std::printf("report: %s\nresults: %s\nlogs: %s\n", (out / "report.md").c_str(),
              (out / "results.json").c_str(), (out / "runs").c_str());
  std::printf("%s\n", plots.substr(0, plots.find('\n')).c_str());
  // Crashes in the paper's experiments fail the command; in the sweeps they are findings (the
  // sweep goes beyond what the vehicle can follow on purpose) and are tabulated.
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
  c->add_option("--docs", opts->docs,
                "Regenerate this Markdown file's compare blocks from the run (between "
                "<!-- compare:results --> or <!-- compare:sweeps --> and <!-- /compare -->; "
                "with --realism <!-- compare:realism -->), and write each block's data beside "
                "it (<name>_compare_results.json, ...); may be given more than once");
  c->add_flag("--realism", opts->realism,
              "Fly every experiment with the realism profile on (estimator error, vibration, "
              "thrust noise; Dryden turbulence in place of the Gauss-Markov one where there is "
              "a mean wind; docs/simulator.md)");
  c->add_option("--seeds", opts->seeds, "Seeds per experiment")->check(CLI::Range(1, 1000));
  c->add_flag("--quick", opts->quick,
              "One seed per experiment and a reduced sweep (4 peak accelerations, 3 step sizes), "
              "for a fast look");
  c->add_flag("--sweep-only", opts->sweep_only,
              "Run only the aggressiveness sweep (not the paper's experiments, the step sweep or "
              "the ablation)");
  c->add_flag("--no-sweeps", opts->no_sweeps,
              "Run only the paper's experiments (no aggressiveness sweep, step sweep or ablation)");
  c->add_option("--keep-logs", opts->keep_logs,
                "Which per-run log.csv files to write: one (seed 1 of every case, the default) "
                "or all")
      ->check(CLI::IsMember({"one", "all"}));
  c->add_option("--sweep-plot-script", opts->sweep_plot_script,
                "The matplotlib script that draws the sweeps' plots");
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
  c->add_flag("--no-latency", opts->no_latency,
              "Skip the latency experiment (circle_latency.yaml at 0/20/40 ms, predictor on/off)");
  c->callback([opts]() { compare_command(*opts); });
}

}  // namespace mavmpc::cli
