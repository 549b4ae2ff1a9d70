#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "data_files.hpp"
#include "mavmpc/experiment/controller_factory.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "mavmpc/experiment/solve_time_bench.hpp"

namespace mavmpc::cli {
namespace {

struct BenchOptions {
  std::string controller;
  std::string scenario = "config/scenarios/step_x.yaml";
  int repetitions = 5000;
};

void bench_command(const BenchOptions& o) {
  const Scenario scenario = load_scenario_file(
      o.scenario == BenchOptions().scenario ? find_shipped_file(o.scenario) : o.scenario);
  std::unique_ptr<Controller> controller = make_controller(o.controller, scenario);
  const std::vector<SolveTimeCase> cases = time_controller(*controller, scenario, o.repetitions);
  std::printf("%s update() wall time, N = %d, dt = %.3f s, %d calls per static case\n",
              controller->name().c_str(), controller->horizon_steps(), controller->horizon_dt_s(),
              o.repetitions);
  std::printf("%-34s %9s %9s %9s %9s | %9s %9s | %9s %9s | %7s\n", "case", "mean[us]", "p50[us]",
              "p99[us]", "max[us]", "fb p50", "fb p99", "prep p50", "prep p99", "iters");
  for (const SolveTimeCase& c : cases) {
    std::printf("%-34s %9.2f %9.2f %9.2f %9.1f | %9.2f %9.2f | %9.2f %9.2f | %7.2f\n",
                c.name.c_str(), c.update_us.mean, c.update_us.p50, c.update_us.p99, c.update_us.max,
                c.feedback_us.p50, c.feedback_us.p99, c.preparation_us.p50, c.preparation_us.p99,
                c.mean_iterations);
  }
  std::printf(
      "update = feedback (state in -> command out) + preparation (for the next tick) [us].\n");
  std::printf("max is dominated by the operating system on a shared machine; read p50 and p99.\n");
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto opts = std::make_shared<BenchOptions>();
  CLI::App* bench = app.add_subcommand(
      "bench", "Solve-time statistics of a controller (static cases and a closed-loop run)");
  bench->add_option("--controller", opts->controller, "Controller: pid, lmpc or nmpc")->required();
  bench->add_option("--scenario", opts->scenario,
                    "Scenario for the closed-loop case and the vehicle/controller settings "
                    "(default: the shipped config/scenarios/step_x.yaml)");
  bench->add_option("--repetitions", opts->repetitions, "Calls per static case")
      ->check(CLI::Range(10, 10000000));
  bench->callback([opts]() { bench_command(*opts); });
}

}  // namespace mavmpc::cli
