#include "mavmpc/experiment/solve_time_bench.hpp"

#include <algorithm>
#include <chrono>
#include <utility>

#include "mavmpc/experiment/closed_loop.hpp"

namespace mavmpc {
namespace {

// The statistics of one case from per-call update and feedback times; the preparation is the
// rest of the update (for controllers without a split it equals the update).
SolveTimeCase make_case(std::string name, const std::vector<double>& update_us,
                        const std::vector<double>& feedback_us, double iterations) {
  std::vector<double> preparation_us(update_us.size());
  for (std::size_t i = 0; i < update_us.size(); ++i) {
    preparation_us[i] = std::max(update_us[i] - feedback_us[i], 0.0);
  }
  SolveTimeCase c;
  c.name = std::move(name);
  c.update_us = timing_stats(update_us);
  c.feedback_us = timing_stats(feedback_us);
  c.preparation_us = timing_stats(std::move(preparation_us));
  c.mean_iterations = iterations / static_cast<double>(std::max<std::size_t>(update_us.size(), 1));
  return c;
}

}  // namespace

SolveTimeCase time_static_case(Controller& controller, const std::string& name,
                               const Vec3& offset_m, bool warm, int repetitions) {
  ReferenceHorizon horizon(std::max(controller.horizon_steps(), 0), controller.horizon_dt_s());
  for (ReferencePoint& p : horizon.points) p.position_m = Vec3(0, 0, 1);
  ControllerInput input;
  input.state.position_m = Vec3(0, 0, 1) + offset_m;
  input.reference = &horizon;
  std::vector<double> update_us, feedback_us;
  update_us.reserve(static_cast<std::size_t>(repetitions));
  feedback_us.reserve(static_cast<std::size_t>(repetitions));
  double iterations = 0.0;
  controller.reset();
  controller.update(input);  // first call builds the warm start
  for (int i = 0; i < repetitions; ++i) {
    if (!warm) controller.reset();
    input.state.time_s = 0.01 * (i + 1);
    const auto t0 = std::chrono::steady_clock::now();
    const ControllerOutput out = controller.update(input);
    const auto t1 = std::chrono::steady_clock::now();
    update_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    feedback_us.push_back(out.info.feedback_time_us);
    iterations += out.info.iterations;
  }
  return make_case(name, update_us, feedback_us, iterations);
}

std::vector<SolveTimeCase> time_controller(Controller& controller, const Scenario& scenario,
                                           int repetitions) {
  std::vector<SolveTimeCase> cases;
  for (bool warm : {true, false}) {
    const std::string suffix = warm ? ", warm" : ", cold";
    cases.push_back(
        time_static_case(controller, "at the reference" + suffix, Vec3::Zero(), warm, repetitions));
    cases.push_back(
        time_static_case(controller, "2 m away in x" + suffix, Vec3(2, 0, 0), warm, repetitions));
    cases.push_back(
        time_static_case(controller, "10 m away in x" + suffix, Vec3(10, 0, 0), warm, repetitions));
  }
  const RunResult run = run_closed_loop(scenario, controller);
  std::vector<double> update_us, feedback_us;
  double iterations = 0.0;
  for (const TickRecord& t : run.ticks) {
    update_us.push_back(t.info.solve_time_us);
    feedback_us.push_back(t.info.feedback_time_us);
    iterations += t.info.iterations;
  }
  cases.push_back(make_case("closed loop: " + scenario.name, update_us, feedback_us, iterations));
  return cases;
}

}  // namespace mavmpc
