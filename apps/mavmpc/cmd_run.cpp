#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/experiment/closed_loop.hpp"
#include "mavmpc/experiment/controller_factory.hpp"
#include "mavmpc/experiment/results_io.hpp"
#include "mavmpc/experiment/scenario.hpp"

namespace mavmpc::cli {
namespace {

int g_exit_code = 0;

struct RunOptions {
  std::string scenario;
  std::string controller;
  std::string out;
  long long seed = -1;
  double duration_s = -1.0;
  bool quiet = false;
};

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path);
  if (!f) throw ConfigError(path.string() + ": cannot write file");
  f << text;
}

void run_command(const RunOptions& o) {
  Scenario scenario = load_scenario_file(o.scenario);
  if (o.seed >= 0) scenario.seed = static_cast<std::uint64_t>(o.seed);
  if (o.duration_s > 0) {
    scenario.duration_s = o.duration_s;
    scenario.metrics_start_s = std::min(scenario.metrics_start_s, 0.5 * o.duration_s);
  }
  scenario.validate();
  std::unique_ptr<Controller> controller = make_controller(o.controller, scenario);

  const std::filesystem::path out(o.out);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw ConfigError(o.out + ": cannot create output directory: " + ec.message());

  const RunResult run = run_closed_loop(scenario, *controller);
  {
    std::ofstream log(out / "log.csv");
    if (!log) throw ConfigError((out / "log.csv").string() + ": cannot write file");
    write_log_csv(log, run);
  }
  write_text(out / "results.json", results_json(run) + "\n");
  if (!o.quiet) {
    std::printf("%s", summary_table({&run}).c_str());
    std::printf("reference peak speed %.2f m/s, peak acceleration %.2f m/s^2\n",
                run.summary.reference_peak_speed_mps, run.summary.reference_peak_acceleration_mps2);
    std::printf("wrote %s and %s\n", (out / "log.csv").c_str(), (out / "results.json").c_str());
  }
  if (run.summary.crashed) set_exit_code(1);
}

}  // namespace

int exit_code() { return g_exit_code; }
void set_exit_code(int code) { g_exit_code = code; }

void add_run_command(CLI::App& app) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand("run",
                                     "Run one closed-loop scenario and write log.csv and "
                                     "results.json");
  run->add_option("--scenario", opts->scenario, "Scenario file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--controller", opts->controller, "Controller: pid, lmpc or nmpc")->required();
  run->add_option("--out", opts->out, "Output directory")->required();
  run->add_option("--seed", opts->seed, "Override the scenario's seed (>= 0)");
  run->add_option("--duration", opts->duration_s, "Override the scenario's duration [s]");
  run->add_flag("--quiet", opts->quiet, "Print nothing on success");
  run->callback([opts]() { run_command(*opts); });
}

}  // namespace mavmpc::cli
