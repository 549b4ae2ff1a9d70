#include <cstdio>
#include <memory>
#include <string>

#include "cli_values.hpp"
#include "commands.hpp"
#include "data_files.hpp"
#include "docs_block.hpp"
#include "mavmpc/control/lmpc.hpp"
#include "mavmpc/control/nmpc.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/experiment/controller_factory.hpp"
#include "mavmpc/experiment/results_page.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "mavmpc/experiment/solve_time_bench.hpp"

namespace mavmpc::cli {
namespace {

struct BenchOptions {
  std::string controller;
  std::string scenario = "config/scenarios/step_x.yaml";
  int repetitions = 5000;
  int horizon = 0;        // 0: the scenario's
  std::string qp_method;  // empty: the scenario's
  std::string docs;       // a page whose bench:<controller> block this run regenerates
};

// The command that regenerates the docs' block, as the block names it.
std::string docs_command(const BenchOptions& o) {
  std::string c = "mavmpc bench --controller " + o.controller;
  if (o.scenario != BenchOptions().scenario) c += " --scenario " + o.scenario;
  if (o.repetitions != BenchOptions().repetitions) {
    c += " --repetitions " + std::to_string(o.repetitions);
  }
  if (o.horizon > 0) c += " --horizon " + std::to_string(o.horizon);
  if (!o.qp_method.empty()) c += " --qp-method " + o.qp_method;
  return c + " --docs " + o.docs;
}

QpMethod parse_qp_method(const std::string& m) {
  if (const auto method = enum_from_name(kQpMethodNames, m)) return *method;
  throw ConfigError("--qp-method '" + m + "': allowed: " + enum_words(kQpMethodNames));
}

void bench_command(const BenchOptions& o) {
  const DocsStampClock clock;
  const std::string block = "bench:" + o.controller;
  if (!o.docs.empty()) check_docs_block(o.docs, block);
  Scenario scenario = load_scenario_file(
      o.scenario == BenchOptions().scenario ? find_shipped_file(o.scenario) : o.scenario);
  if (o.horizon > 0) {
    // Same horizon length, finer or coarser grid: N steps of (N0 dt0) / N.
    const double length_s = scenario.lmpc.horizon_steps * scenario.lmpc.dt_s;
    for (auto* s : {&scenario.lmpc.horizon_steps, &scenario.nmpc.horizon_steps}) *s = o.horizon;
    scenario.lmpc.dt_s = length_s / o.horizon;
    scenario.nmpc.dt_s = length_s / o.horizon;
  }
  if (!o.qp_method.empty()) {
    scenario.lmpc.qp_method = parse_qp_method(o.qp_method);
    scenario.nmpc.qp_method = scenario.lmpc.qp_method;
  }
  // The bare controller (no reference governor, no stale-state watchdog): the cases time the
  // problem their labels name (the governor would cut the 10 m offset to its step limit).
  std::unique_ptr<Controller> controller = make_bare_controller(o.controller, scenario);
  const std::vector<SolveTimeCase> cases = time_controller(*controller, scenario, o.repetitions);
  std::string qp_method;
  if (const auto* l = dynamic_cast<const LinearMpc*>(controller.get())) {
    qp_method = to_string(l->qp_method());
  } else if (const auto* n = dynamic_cast<const NonlinearMpc*>(controller.get())) {
    qp_method = to_string(n->qp_method());
  }
  std::printf("%s (bare) update() wall time, N = %d, dt = %.4f s%s, %d calls per static case\n",
              controller->name().c_str(), controller->horizon_steps(), controller->horizon_dt_s(),
              qp_method.empty() ? "" : (", QP " + qp_method).c_str(), o.repetitions);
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
  if (!o.docs.empty()) {
    BenchPageRun run;
    run.controller = controller->name();
    run.split = dynamic_cast<const NonlinearMpc*>(controller.get()) != nullptr;
    run.horizon_steps = controller->horizon_steps();
    run.dt_s = controller->horizon_dt_s();
    run.qp_method = qp_method;
    run.repetitions = o.repetitions;
    run.cases = cases;
    write_docs_block(o.docs, block, bench_page_data(run, clock.stamp(docs_command(o))));
  }
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto opts = std::make_shared<BenchOptions>();
  CLI::App* bench = app.add_subcommand(
      "bench", "Solve-time statistics of a controller (static cases and a closed-loop run)");
  bench->add_option("--controller", opts->controller, cli::controller_option_help())->required();
  bench->add_option("--scenario", opts->scenario,
                    "Scenario for the closed-loop case and the vehicle/controller settings "
                    "(default: the shipped config/scenarios/step_x.yaml)");
  bench->add_option("--repetitions", opts->repetitions, "Calls per static case")
      ->check(CLI::Range(10, 10000000));
  bench
      ->add_option("--horizon", opts->horizon,
                   "MPC horizon steps N over the scenario's horizon length (dt = length / N)")
      ->check(CLI::Range(1, 200));
  bench
      ->add_option("--qp-method", opts->qp_method,
                   "MPC QP path: " + enum_words(kQpMethodNames, " or "))
      ->check(CLI::IsMember(enum_word_list(kQpMethodNames)));
  bench->add_option("--docs", opts->docs,
                    "Regenerate this Markdown file's bench:<controller> block (e.g. "
                    "docs/results.md) from the run, and write the data beside it "
                    "(<name>_bench_<controller>.json)");
  bench->callback([opts]() { bench_command(*opts); });
}

}  // namespace mavmpc::cli
