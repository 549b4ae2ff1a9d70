#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "cli_values.hpp"
#include "commands.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/core/output_files.hpp"
#include "mavmpc/experiment/closed_loop.hpp"
#include "mavmpc/experiment/controller_factory.hpp"
#include "mavmpc/experiment/results_io.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "mavmpc/trajectory/csv_trajectory.hpp"

namespace mavmpc::cli {
namespace {

int g_exit_code = 0;

// SIGINT / SIGTERM during a run: the runner stops after the tick in flight and the partial run
// is written with "complete": false (docs/robustness.md).
std::atomic<bool> g_stop_requested{false};
volatile std::sig_atomic_t g_stop_signal = 0;
static_assert(std::atomic<bool>::is_always_lock_free, "the stop flag is set in a signal handler");

extern "C" void request_stop(int signal) {
  g_stop_signal = signal;
  g_stop_requested.store(true);
}

// Installs the stop handler for the lifetime of the object, then restores the previous one.
class StopOnSignal {
 public:
  StopOnSignal() {
    struct sigaction sa {};
    sa.sa_handler = request_stop;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopOnSignal() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

struct RunOptions {
  std::string scenario;
  std::string controller;
  std::string out;
  std::optional<std::string> seed;
  std::optional<std::string> duration_s;
  bool quiet = false;
};

// The command-line overrides, checked with the ranges (and words) of the scenario's own keys.
void apply_overrides(const RunOptions& o, Scenario* scenario) {
  if (o.seed) {
    scenario->seed =
        static_cast<std::uint64_t>(parse_whole_number("--seed", *o.seed, 0, kMaxScenarioSeed));
  }
  if (o.duration_s) apply_duration_override(*o.duration_s, scenario);
}

void run_command(const RunOptions& o) {
  Scenario scenario = load_scenario_file(o.scenario);
  if (const auto* csv = dynamic_cast<const CsvTrajectory*>(scenario.trajectory.get())) {
    for (const std::string& w : csv->warnings())
      std::fprintf(stderr, "mavmpc: warning: %s\n", w.c_str());
  }
  apply_overrides(o, &scenario);
  scenario.validate();
  std::unique_ptr<Controller> controller = make_controller(o.controller, scenario);
  for (const std::string& w : run_warnings(scenario, o.controller)) {
    std::fprintf(stderr, "mavmpc: warning: %s\n", w.c_str());
  }

  // One run per directory: a second run into it is refused while this one holds the lock.
  const OutputDirectoryLock lock(o.out, "mavmpc run --scenario " + o.scenario + " --controller " +
                                            o.controller + " seed " +
                                            std::to_string(scenario.seed));
  const std::filesystem::path out = lock.dir();
  // results.json marks a complete set: remove the earlier one first, so a run killed before it
  // writes its own leaves no results.json beside a new log.
  remove_outputs(out, {"results.json"});

  g_stop_requested.store(false);
  // Over the run and the writing: a signal while the files are written (a second or more for a
  // long run) lets them be finished first, and is said, instead of dropping the run unseen.
  const StopOnSignal stop_on_signal;
  RunResult run = run_closed_loop(scenario, *controller, &g_stop_requested);
  if (!run.summary.complete && g_stop_signal != 0) {
    run.summary.stop_reason = std::string(g_stop_signal == SIGTERM ? "SIGTERM" : "SIGINT") + ": " +
                              run.summary.stop_reason;
  }
  const bool stopped_in_flight = g_stop_signal != 0;
  {
    AtomicFile log(out / "log.csv");
    write_log_csv(log.stream(), run);
    log.commit();
  }
  write_file_atomically(out / "results.json", results_json(run) + "\n");  // last: the mark
  if (!stopped_in_flight && g_stop_signal != 0) {
    const int sig = static_cast<int>(g_stop_signal);
    std::fprintf(stderr,
                 "mavmpc: %s received while writing the outputs: the run was complete and its "
                 "log.csv and results.json were finished first (exit %d)\n",
                 sig == SIGTERM ? "SIGTERM" : "SIGINT", 128 + sig);
    set_exit_code(128 + sig);
    return;
  }
  if (!o.quiet || !run.summary.complete) {
    std::printf("%s", summary_table({&run}).c_str());
    std::printf("reference peak speed %.2f m/s, peak acceleration %.2f m/s^2\n",
                run.summary.reference_peak_speed_mps, run.summary.reference_peak_acceleration_mps2);
    std::printf("wrote %s and %s\n", (out / "log.csv").c_str(), (out / "results.json").c_str());
  }
  // Exit codes (docs/robustness.md): 0 flew and followed, 1 crashed or failed, 2 bad input,
  // 3 flew but could not follow the reference as given, 128 + signal when stopped by one.
  if (!run.summary.complete) {
    set_exit_code(128 + (g_stop_signal != 0 ? static_cast<int>(g_stop_signal) : SIGINT));
  } else if (run.summary.crashed) {
    set_exit_code(1);
  } else if (could_not_follow(run.summary)) {
    set_exit_code(3);
  }
}

}  // namespace

int exit_code() { return g_exit_code; }
void set_exit_code(int code) { g_exit_code = code; }

void add_run_command(CLI::App& app) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand("run",
                                     "Run one closed-loop scenario and write log.csv and "
                                     "results.json");
  // No CLI11 file check: the loader says why a file cannot be read (a symlink loop, no
  // permission, ...).
  run->add_option("--scenario", opts->scenario, "Scenario file (YAML)")->required();
  run->add_option("--controller", opts->controller, cli::controller_option_help())->required();
  run->add_option("--out", opts->out, "Output directory (locked while the run writes it)")
      ->required();
  run->add_option("--seed", opts->seed,
                  "Override the scenario's seed (a whole number in [0, 2147483647])");
  run->add_option("--duration", opts->duration_s,
                  "Override the scenario's duration [s] (at least one control tick)");
  run->add_flag("--quiet", opts->quiet, "Print nothing on success");
  run->callback([opts]() { run_command(*opts); });
}

}  // namespace mavmpc::cli
