// The closed-loop runner and the comparison from Python: results as the results.json dicts and
// the per-tick log as numpy arrays, files only when an output folder is given.

#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "bindings.hpp"
#include "mavmpc/control/reference_governor.hpp"
#include "mavmpc/control/stale_state_watchdog.hpp"
#include "mavmpc/experiment/closed_loop.hpp"
#include "mavmpc/experiment/comparison.hpp"
#include "mavmpc/experiment/controller_factory.hpp"
#include "mavmpc/experiment/results_io.hpp"
#include "python_controller.hpp"

namespace mavmpc::python {
namespace {

namespace fs = std::filesystem;

// The results.json text parsed by Python's json module: the same keys and the same doubles
// (nlohmann writes the shortest round-trip form), NaN as None.
py::object parse_json(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

using Getter = std::function<double(const TickRecord&)>;

// The numeric columns of log.csv, in its order, at full precision.
std::vector<std::pair<std::string, Getter>> log_columns() {
  std::vector<std::pair<std::string, Getter>> c;
  auto add = [&c](std::string name, Getter g) { c.emplace_back(std::move(name), std::move(g)); };
  add("time_s", [](const TickRecord& t) { return t.time_s; });
  for (const char* prefix : {"", "est_"}) {
    const bool est = prefix[0] != '\0';
    auto s = [est](const TickRecord& t) -> const VehicleState& {
      return est ? t.estimate : t.truth;
    };
    const char* axes[] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) {
      add(std::string(prefix) + axes[i] + "_m",
          [s, i](const TickRecord& t) { return s(t).position_m(i); });
    }
    for (int i = 0; i < 3; ++i) {
      add(std::string(prefix) + "v" + axes[i] + "_mps",
          [s, i](const TickRecord& t) { return s(t).velocity_mps(i); });
    }
    add(std::string(prefix) + "roll_rad",
        [s](const TickRecord& t) { return euler_from_quaternion(s(t).attitude).roll_rad; });
    add(std::string(prefix) + "pitch_rad",
        [s](const TickRecord& t) { return euler_from_quaternion(s(t).attitude).pitch_rad; });
    add(std::string(prefix) + "yaw_rad",
        [s](const TickRecord& t) { return euler_from_quaternion(s(t).attitude).yaw_rad; });
  }
  const char* axes[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    add(std::string("ref_") + axes[i] + "_m",
        [i](const TickRecord& t) { return t.reference.position_m(i); });
  }
  for (int i = 0; i < 3; ++i) {
    add(std::string("ref_v") + axes[i] + "_mps",
        [i](const TickRecord& t) { return t.reference.velocity_mps(i); });
  }
  for (int i = 0; i < 3; ++i) {
    add(std::string("ref_a") + axes[i] + "_mps2",
        [i](const TickRecord& t) { return t.reference.acceleration_mps2(i); });
  }
  add("ref_yaw_rad", [](const TickRecord& t) { return t.reference.yaw_rad; });
  add("cmd_roll_rad", [](const TickRecord& t) { return t.command.roll_rad; });
  add("cmd_pitch_rad", [](const TickRecord& t) { return t.command.pitch_rad; });
  add("cmd_yaw_rate_radps", [](const TickRecord& t) { return t.command.yaw_rate_radps; });
  add("cmd_thrust_n", [](const TickRecord& t) { return t.command.thrust_n; });
  for (int i = 0; i < 3; ++i) {
    add(std::string("fext_est_") + axes[i] + "_n",
        [i](const TickRecord& t) { return t.external_force_est_n(i); });
  }
  for (int i = 0; i < 3; ++i) {
    add(std::string("fext_true_") + axes[i] + "_n",
        [i](const TickRecord& t) { return t.external_force_true_n(i); });
  }
  for (int i = 0; i < 3; ++i) {
    add(std::string("wind_") + axes[i] + "_mps",
        [i](const TickRecord& t) { return t.wind_mps(i); });
  }
  return c;
}

// The log as {column: numpy array}: the columns of log.csv (same names, same order, full
// precision; status as str, iterations as int, saturated and odometry_fresh as bool).
py::dict log_dict(const RunResult& run) {
  const auto n = static_cast<py::ssize_t>(run.ticks.size());
  py::dict log;
  for (const auto& [name, get] : log_columns()) {
    py::array_t<double> a(n);
    double* p = a.mutable_data();
    for (py::ssize_t k = 0; k < n; ++k) p[k] = get(run.ticks[static_cast<std::size_t>(k)]);
    log[name.c_str()] = a;
  }
  py::list status;
  py::array_t<std::int64_t> iterations(n);
  py::array_t<double> solve(n);
  py::array_t<bool> saturated(n);
  py::array_t<bool> fresh(n);
  for (py::ssize_t k = 0; k < n; ++k) {
    const TickRecord& t = run.ticks[static_cast<std::size_t>(k)];
    status.append(to_string(t.status));
    iterations.mutable_data()[k] = t.info.iterations;
    solve.mutable_data()[k] = t.info.solve_time_us;
    saturated.mutable_data()[k] = t.saturated;
    fresh.mutable_data()[k] = t.odometry_fresh;
  }
  log["status"] = py::module_::import("numpy").attr("array")(status, "U");
  log["iterations"] = iterations;
  log["solve_time_us"] = solve;
  log["saturated"] = saturated;
  log["odometry_fresh"] = fresh;
  return log;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream f(path);
  if (!f) throw ConfigError(path.string() + ": cannot write file");
  f << text;
}

// log.csv and results.json of one run into dir, as `mavmpc run --out dir` writes them.
void write_run(const fs::path& dir, const RunResult& run) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw ConfigError(dir.string() + ": cannot create output directory: " + ec.message());
  {
    std::ofstream log(dir / "log.csv");
    if (!log) throw ConfigError((dir / "log.csv").string() + ": cannot write file");
    write_log_csv(log, run);
  }
  write_text(dir / "results.json", results_json(run) + "\n");
}

// The controller to run: a name builds it as the CLI does; a built-in controller object or a
// Python object runs behind the same watchdog and reference governor when guarded.
struct RunController {
  std::unique_ptr<Controller> controller;
  PythonController* python = nullptr;  // owned by `controller` when not null
};

RunController resolve_controller(const Scenario& scenario, const py::object& c, bool guarded) {
  RunController r;
  if (py::isinstance<py::str>(c)) {
    const std::string name = py::cast<std::string>(c);
    r.controller = guarded ? make_controller(name, scenario) : make_bare_controller(name, scenario);
    return r;
  }
  std::unique_ptr<Controller> inner;
  if (py::isinstance<Controller>(c)) {
    inner = std::make_unique<ForwardingController>(py::cast<Controller&>(c));
  } else {
    auto python = std::make_unique<PythonController>(c);
    r.python = python.get();
    inner = std::move(python);
  }
  if (!guarded) {
    r.controller = std::move(inner);
    return r;
  }
  const VehicleParams model = model_vehicle(scenario.vehicle, scenario.faults);
  auto governed =
      std::make_unique<ReferenceGovernor>(std::move(inner), model, scenario.reference_governor);
  r.controller =
      std::make_unique<StaleStateWatchdog>(std::move(governed), model, scenario.watchdog);
  return r;
}

py::tuple run(const Scenario& scenario, const py::object& controller, bool guarded,
              const std::optional<std::string>& out) {
  scenario.validate();
  RunController c = resolve_controller(scenario, controller, guarded);
  RunResult result;
  std::atomic<bool> stop{false};
  // Ctrl-C stops the run after the tick in flight and raises KeyboardInterrupt here.
  run_interruptibly([&] { result = run_closed_loop(scenario, *c.controller, &stop); }, &stop);
  if (c.python != nullptr) c.python->rethrow_if_failed();
  if (out) write_run(fs::path(*out), result);
  return py::make_tuple(parse_json(results_json(result)), log_dict(result));
}

py::tuple compare(const std::vector<Scenario>& scenarios,
                  const std::vector<std::string>& controllers, int seeds, int threads,
                  const std::optional<std::string>& out) {
  if (scenarios.empty()) throw ConfigError("compare: no scenarios given");
  if (seeds < 1 || seeds > 1000) {
    throw ConfigError("compare: 'seeds' = " + std::to_string(seeds) + ": must be in [1, 1000]");
  }
  if (threads < 1 || threads > 256) {
    throw ConfigError("compare: 'threads' = " + std::to_string(threads) + ": must be in [1, 256]");
  }
  for (const Scenario& s : scenarios) s.validate();
  const std::vector<ComparisonJob> jobs = comparison_jobs(scenarios.size(), controllers, seeds);
  std::vector<RunResult> runs;
  {
    py::gil_scoped_release release;
    runs = run_comparison(scenarios, jobs, threads);
  }
  const std::vector<ComparisonAggregate> aggregates = aggregate_runs(runs);
  const std::string json = comparison_json(runs, aggregates);
  if (out) {
    const fs::path dir(*out);
    for (const RunResult& r : runs) {
      write_run(dir / "runs" / r.scenario / r.controller / ("seed" + std::to_string(r.seed)), r);
    }
    write_text(dir / "results.json", json + "\n");
    write_text(dir / "report.md",
               comparison_report(aggregates, seeds, "Plots are not drawn by mavmpc.compare()."));
  }
  py::list logs;
  for (const RunResult& r : runs) logs.append(log_dict(r));
  return py::make_tuple(parse_json(json), logs);
}

}  // namespace

void bind_experiment(py::module_& m) {
  m.def("_run", &run, py::arg("scenario"), py::arg("controller"), py::arg("guarded") = true,
        py::arg("out") = py::none(),
        "Flies one closed-loop run of the scenario (validated first) and returns (results, "
        "log): results is the results.json dict of `mavmpc run` (same keys, same numbers, None "
        "for NaN); log maps each log.csv column (world frame, SI units, angles in rad) to a "
        "numpy array with one entry per controller tick, at full precision.\n\n"
        "controller: 'pid', 'lmpc' or 'nmpc' (built from the scenario's settings exactly as the "
        "CLI does), a built-in controller object (LinearMpc, NonlinearMpc, PidController), or "
        "any Python object with update(input: ControllerInput) -> AttitudeCommand | "
        "ControllerOutput (optional: name, horizon_steps, horizon_dt_s, reset()); a Python "
        "controller is called with the GIL held once per tick (slower: see the README). A "
        "command outside the vehicle limits ends the run as crashed; an exception in it stops "
        "the run and is raised here.\n\n"
        "guarded: run it behind the scenario's stale-state watchdog and reference governor, as "
        "every controller in the CLI (default). out: a folder to write log.csv and results.json "
        "into, as `mavmpc run --out`; nothing is written when None. The C++ loop runs with the "
        "GIL released.");
  m.def("_compare", &compare, py::arg("scenarios"), py::arg("controllers") = controller_names(),
        py::arg("seeds") = 1, py::arg("threads") = 1, py::arg("out") = py::none(),
        "Every scenario for every controller (names) over seeds 1..seeds, on `threads` C++ "
        "threads with the GIL released (each seed replaces the scenario's). Returns (results, "
        "logs): results is the results.json dict of `mavmpc compare` ({'runs': [...], "
        "'aggregates': [...]}), logs the log dict of each run in the order of results['runs']. "
        "With out, writes results.json, report.md and runs/<scenario>/<controller>/seed<N>/ "
        "there.");
  m.def("controller_names", &controller_names, "The built-in controller names.");
}

}  // namespace mavmpc::python
