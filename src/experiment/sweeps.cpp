#include "mavmpc/experiment/sweeps.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>

#include "core/embedded_files.hpp"
#include "core/yaml_map.hpp"
#include "experiment/scenario_yaml.hpp"
#include "experiment/sweeps_internal.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/trajectory/step_trajectory.hpp"
#include "mavmpc/trajectory/time_scaled_trajectory.hpp"
#include "mavmpc/trajectory/trajectory_stats.hpp"

namespace mavmpc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The weights of the authors' public release, in the key format of a scenario's controller
// sections (compiled into the library, core/embedded_files.hpp).
constexpr const char* kReleasedLinearFile = "config/released/linear_mpc_firefly.yaml";
constexpr const char* kReleasedNonlinearFile = "config/released/nonlinear_mpc_neo11.yaml";

std::string fixed(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

// Largest tilt the reference asks for without wind: the thrust direction is a + g e_z (eq. 3b).
double reference_peak_tilt_rad(const Trajectory& traj, double t_end) {
  double best = 0.0;
  const long steps = static_cast<long>(std::ceil(t_end / 1e-3));
  for (long k = 0; k <= steps; ++k) {
    const Vec3 f = traj.sample(std::min(1e-3 * static_cast<double>(k), t_end)).acceleration_mps2 +
                   Vec3(0.0, 0.0, kGravity);
    best = std::max(best, std::atan2(f.head<2>().norm(), f.z()));
  }
  return best;
}

void fill_reference(SweepPoint* p) {
  const TrajectoryPeaks peaks = trajectory_peaks(*p->scenario.trajectory, p->scenario.duration_s);
  p->reference_peak_speed_mps = peaks.max_speed_mps;
  p->reference_peak_acceleration_mps2 = peaks.max_acceleration_mps2;
  p->reference_peak_tilt_rad =
      reference_peak_tilt_rad(*p->scenario.trajectory, p->scenario.duration_s);
}

// A point of a sweep: its section, the shipped scenario it starts from and the controllers.
SweepPoint sweep_point(const char* section, const Scenario& base,
                       const std::vector<std::string>& controllers) {
  SweepPoint p;
  p.section = section;
  p.base = base.name;
  p.controllers = controllers;
  p.scenario = base;
  return p;
}

}  // namespace

namespace detail {

const SweepPoint* find_point(const SweepResults& r, const std::string& scenario) {
  for (const SweepPoint& p : r.points) {
    if (p.scenario.name == scenario) return &p;
  }
  return nullptr;
}

const ComparisonAggregate* find_aggregate(const SweepResults& r, const std::string& scenario,
                                          const std::string& controller) {
  for (const ComparisonAggregate& a : r.aggregates) {
    if (a.scenario == scenario && a.controller == controller) return &a;
  }
  return nullptr;
}

std::vector<const SweepPoint*> section_points(const SweepResults& r, const std::string& section) {
  std::vector<const SweepPoint*> out;
  for (const SweepPoint& p : r.points) {
    if (p.section == section) out.push_back(&p);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const SweepPoint* a, const SweepPoint* b) { return a->value < b->value; });
  return out;
}

bool flies(const SweepPoint& p, const std::string& controller) {
  return std::find(p.controllers.begin(), p.controllers.end(), controller) != p.controllers.end();
}

}  // namespace detail

using detail::find_aggregate;
using detail::section_points;

const std::vector<std::string> kAblationVariants = {"identical",
                                                    "released",
                                                    "released_25deg",
                                                    "released_no_rdelta",
                                                    "identical_rdelta",
                                                    "identical_rdelta_x10",
                                                    "identical_rdelta_x100"};

std::vector<double> default_sweep_peak_accelerations(bool quick) {
  if (quick) return {2.0, 7.5, 11.0};
  return {2.0, 3.0, 4.0, 5.5, 6.5, 7.5, 9.0, 11.0, 13.0};
}

std::vector<double> default_step_sizes(bool quick) {
  if (quick) return {0.5, 2.0, 8.0};
  return {0.5, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0};
}

std::vector<SweepPoint> aggressiveness_sweep(const Scenario& aggressive,
                                             const std::vector<double>& peak_accelerations_mps2,
                                             const std::vector<std::string>& controllers) {
  const std::string where = aggressive.source + ": aggressiveness sweep";
  const double t_traj = aggressive.trajectory ? aggressive.trajectory->duration_s() : kNaN;
  if (!(t_traj > 0.0) || !std::isfinite(t_traj)) {
    throw ConfigError(where + ": the trajectory must have a finite, positive duration (got " +
                      format_number(t_traj) + " s)");
  }
  const double a0 = trajectory_peaks(*aggressive.trajectory, t_traj).max_acceleration_mps2;
  if (!(a0 > 0.0)) throw ConfigError(where + ": the trajectory does not accelerate");
  // The shipped point (speed 1) is always in, so the sweep contains the headline experiment.
  std::vector<double> speeds = {1.0};
  for (double a : peak_accelerations_mps2) {
    require_in_range(where, "peak acceleration [m/s^2]", a, Range::positive());
    const double s = std::sqrt(a / a0);  // a scales with speed^2
    if (std::none_of(speeds.begin(), speeds.end(),
                     [&](double x) { return std::abs(x - s) < 5e-3 * s; })) {
      speeds.push_back(s);
    }
  }
  std::sort(speeds.begin(), speeds.end());
  // The hover after the trajectory stays as long as in the shipped scenario.
  const double hover_after_s = std::max(0.0, aggressive.duration_s - t_traj);
  std::vector<SweepPoint> out;
  for (double s : speeds) {
    SweepPoint p = sweep_point("aggressiveness", aggressive, controllers);
    p.speed = s;
    p.scenario.trajectory = std::make_shared<TimeScaledTrajectory>(aggressive.trajectory, s);
    p.scenario.duration_s = t_traj / s + hover_after_s;
    p.scenario.reference_governor.enabled = false;  // the sweep is about the controllers
    fill_reference(&p);
    p.value = p.reference_peak_acceleration_mps2;
    p.scenario.name = "sweep_aggressive_a" + fixed(p.value, 2);
    p.scenario.description =
        aggressive.name + " at speed x" + fixed(s, 3) + " (peak " + fixed(p.value, 2) + " m/s^2)";
    p.scenario.validate();
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<SweepPoint> step_sweep(const Scenario& step, const std::vector<double>& sizes_m,
                                   const std::vector<std::string>& controllers) {
  const std::string where = step.source + ": step sweep";
  const auto* base = dynamic_cast<const StepTrajectory*>(step.trajectory.get());
  if (base == nullptr || !step.step) throw ConfigError(where + ": not a step scenario");
  const double base_size = base->amplitude_m().norm();
  if (!(base_size > 0.0)) throw ConfigError(where + ": the base step has zero size");
  const ReferencePoint before = base->sample(base->step_time_s() - 1.0);
  const ReferencePoint after = base->sample(base->step_time_s());
  std::vector<SweepPoint> out;
  for (double size : sizes_m) {
    require_in_range(where, "step size [m]", size, Range::positive());
    SweepPoint p = sweep_point("step", step, controllers);
    p.value = size;
    const Vec3 amplitude = base->amplitude_m() * (size / base_size);
    p.scenario.trajectory = std::make_shared<StepTrajectory>(
        base->start_m(), before.yaw_rad, amplitude, base->step_time_s(),
        wrap_angle(after.yaw_rad - before.yaw_rad));
    const int axis = step.step->axis;
    p.scenario.step = StepSpec{axis, base->step_time_s(), base->start_m()(axis),
                               base->start_m()(axis) + amplitude(axis)};
    p.scenario.reference_governor.enabled = false;  // it would cut steps beyond 3 m into pieces
    p.scenario.name = "sweep_step_" + fixed(size, 1) + "m";
    p.scenario.description = step.name + " with a " + fixed(size, 1) + " m step";
    p.scenario.validate();
    out.push_back(std::move(p));
  }
  return out;
}

void apply_released_weights(const std::string& text, const std::string& source, Scenario* s) {
  const detail::YamlMap m = detail::YamlMap::parse(text, source);
  if (m.has("lmpc")) lmpc_from_yaml(m.map("lmpc"), &s->lmpc);
  if (m.has("nmpc")) nmpc_from_yaml(m.map("nmpc"), &s->nmpc);
  const detail::YamlMap l = m.map("limits");
  s->vehicle.limits.roll_max_rad = l.angle_deg("roll_max_deg", Range::any());
  s->vehicle.limits.pitch_max_rad = l.angle_deg("pitch_max_deg", Range::any());
  l.finish();
  m.finish();
  m.validate_at(s->vehicle, source);  // its fields are named "limits.roll_max_deg"
}

void apply_ablation_variant(const std::string& variant, Scenario* s) {
  if (std::find(kAblationVariants.begin(), kAblationVariants.end(), variant) ==
      kAblationVariants.end()) {
    std::string allowed;
    for (const std::string& v : kAblationVariants) allowed += (allowed.empty() ? "" : ", ") + v;
    throw ConfigError("ablation: unknown variant '" + variant + "': allowed: " + allowed);
  }
  if (variant == "identical") return;
  // The two files over the scenario, as if its controller section and vehicle gave them.
  Scenario released = *s;
  for (const char* file : {kReleasedLinearFile, kReleasedNonlinearFile}) {
    apply_released_weights(detail::embedded_file(file), file, &released);
  }
  if (variant.rfind("released", 0) == 0) {
    s->lmpc = released.lmpc;
    s->nmpc = released.nmpc;
  }
  if (variant == "released_25deg") s->vehicle.limits = released.vehicle.limits;
  if (variant == "released_no_rdelta") s->lmpc.r_delta_command = Vec3::Zero();
  if (variant.rfind("identical_rdelta", 0) == 0) {
    // The linear file's R_delta, and 10 and 100 times it: what the input-rate weight trades.
    const double scale = variant == "identical_rdelta"       ? 1.0
                         : variant == "identical_rdelta_x10" ? 10.0
                                                             : 100.0;
    s->lmpc.r_delta_command = scale * released.lmpc.r_delta_command;
    s->nmpc.r_delta_command = scale * released.lmpc.r_delta_command;
  }
}

std::vector<SweepPoint> ablation(const std::vector<Scenario>& bases) {
  std::vector<SweepPoint> out;
  for (const std::string& v : kAblationVariants) {
    for (const Scenario& base : bases) {
      // The NMPC's file has no R_delta: without it the NMPC run is the "released" one again.
      SweepPoint p =
          sweep_point("ablation", base,
                      v == "released_no_rdelta" ? std::vector<std::string>{"lmpc"}
                                                : std::vector<std::string>{"lmpc", "nmpc"});
      p.variant = v;
      apply_ablation_variant(v, &p.scenario);
      p.scenario.name = "ablation_" + v + "_" + base.name;
      fill_reference(&p);
      p.scenario.validate();
      out.push_back(std::move(p));
    }
  }
  return out;
}

SweepResults run_sweep(const std::vector<SweepPoint>& points, int seeds, int threads,
                       const ComparisonProgress& progress) {
  SweepResults r;
  r.points = points;
  r.seeds = seeds;
  std::vector<Scenario> scenarios;
  std::vector<ComparisonJob> jobs;
  for (std::size_t i = 0; i < points.size(); ++i) {
    scenarios.push_back(points[i].scenario);
    for (const std::string& c : points[i].controllers) {
      for (int k = 1; k <= seeds; ++k) jobs.push_back({i, c, static_cast<std::uint64_t>(k)});
    }
  }
  r.runs = run_comparison(scenarios, jobs, threads, progress);
  r.aggregates = aggregate_runs(r.runs);
  return r;
}

MeanStd nmpc_lmpc_rmse_ratio(const SweepResults& r, const SweepPoint& point) {
  std::map<std::uint64_t, double> lmpc, nmpc;
  for (const RunResult& run : r.runs) {
    if (run.scenario != point.scenario.name) continue;
    if (run.controller == "lmpc") lmpc[run.seed] = run.summary.rmse.xyz;
    if (run.controller == "nmpc") nmpc[run.seed] = run.summary.rmse.xyz;
  }
  std::vector<double> ratios;
  for (const auto& [seed, l] : lmpc) {
    const auto n = nmpc.find(seed);
    if (n != nmpc.end() && l > 0.0) ratios.push_back(n->second / l);
  }
  return mean_std(ratios);
}

int limited_runs(const SweepResults& r, const SweepPoint& point) {
  int n = 0;
  for (const RunResult& run : r.runs) {
    const RunSummary& s = run.summary;
    if (run.scenario == point.scenario.name &&
        (s.reference_limited_ticks > 0 || s.stale_state_ticks > 0 || s.deadline_misses > 0)) {
      ++n;
    }
  }
  return n;
}

bool follows(const SweepResults& r, const SweepPoint& point, const std::string& controller) {
  const ComparisonAggregate* a = find_aggregate(r, point.scenario.name, controller);
  if (a == nullptr || a->crashed > 0) return false;
  // A step starts with the whole step as error: there, following means rising to 90 % in every
  // run.
  if (point.scenario.step) return a->rise_time_s.count == a->runs;
  return a->max_error_m.count > 0 && a->max_error_m.mean < kFollowMaxErrorM;
}

double clearly_better_from_mps2(const SweepResults& r) {
  const std::vector<const SweepPoint*> pts = section_points(r, "aggressiveness");
  double from = kNaN;
  for (auto it = pts.rbegin(); it != pts.rend(); ++it) {
    const MeanStd q = nmpc_lmpc_rmse_ratio(r, **it);
    if (!(q.count > 0 && q.mean <= kClearlyBetterRatio)) break;
    from = (*it)->value;
  }
  return from;
}

double stops_following_at(const SweepResults& r, const std::string& section,
                          const std::string& controller) {
  for (const SweepPoint* p : section_points(r, section)) {
    if (detail::flies(*p, controller) && !follows(r, *p, controller)) return p->value;
  }
  return kNaN;
}

}  // namespace mavmpc
