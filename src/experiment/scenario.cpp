#include "mavmpc/experiment/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/text_file.hpp"
#include "core/yaml_map.hpp"
#include "core/yaml_settings.hpp"
#include "experiment/faults_yaml.hpp"
#include "experiment/scenario_yaml.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/trajectory/mission_trajectory.hpp"
#include "mavmpc/trajectory/step_trajectory.hpp"
#include "model/vehicle_yaml.hpp"
#include "sim/sim_yaml.hpp"
#include "trajectory/trajectory_yaml.hpp"

namespace mavmpc {

namespace {

// faults.model.mass_scale gives the controllers a heavier or lighter model of the vehicle; its
// hover thrust must still lie strictly inside the thrust range, or every controller refuses the
// model. Say so here, naming the scenario and the fault key, not later in a controller's words.
void validate_model_mass(const Scenario& s) {
  const double scale = s.faults.model_mass_scale;
  if (scale == 1.0) return;
  const double plant_hover_n = s.vehicle.hover_thrust_n();
  const CommandLimits& l = s.vehicle.limits;
  const double model_hover_n = scale * plant_hover_n;
  if (model_hover_n > l.thrust_min_n && model_hover_n < l.thrust_max_n) return;
  const double lo = std::max(0.5, l.thrust_min_n / plant_hover_n);
  const double hi = std::min(2.0, l.thrust_max_n / plant_hover_n);
  throw ConfigError(s.source + ": 'faults.model.mass_scale' = " + format_number(scale) +
                    ": the controllers' model of vehicle '" + s.vehicle.name + "' would weigh " +
                    format_number(scale * s.vehicle.mass_kg) + " kg and hover at " +
                    format_number(model_hover_n) + " N, outside its thrust range (" +
                    format_number(l.thrust_min_n) + ", " + format_number(l.thrust_max_n) +
                    ") N: must be in (" + format_number(lo) + ", " + format_number(hi) + ")");
}

}  // namespace

void Scenario::validate() const {
  vehicle.validate(source);
  sim.validate(source);
  wind.validate(source);
  sensor.validate(source);
  safety.validate(source);
  pid.validate(source + ": controller.pid");
  lmpc.validate(source + ": controller.lmpc");
  nmpc.validate(source + ": controller.nmpc");
  observer.validate(source + ": observer");
  integral_action.validate(source + ": observer.integral");
  watchdog.validate(source + ": controller");
  reference_governor.validate(source + ": controller.reference_governor");
  predictor.validate(source + ": predictor");
  engagement.validate(source + ": observer");
  land_detector.validate(source + ": landing_detector");
  faults.validate(source, static_cast<int>(vehicle.rotors.size()));
  validate_model_mass(*this);
  require_in_range(source, "duration_s", duration_s, scenario_duration_range());
  require_in_range(source, "seed", static_cast<double>(seed),
                   Range::closed(0.0, static_cast<double>(kMaxScenarioSeed)));
  require_in_range(source, "control_rate_hz", control_rate_hz, Range::closed(1.0, sim.rate_hz));
  if (duration_s * control_rate_hz < 1.0) {
    throw ConfigError(source + ": 'duration_s' = " + format_number(duration_s) +
                      ": must be at least one control tick (" +
                      format_number(1.0 / control_rate_hz) + " s at " +
                      format_number(control_rate_hz) + " Hz)");
  }
  const double ratio = sim.rate_hz / control_rate_hz;
  if (std::abs(ratio - std::round(ratio)) > 1e-9) {
    throw ConfigError(source + ": 'control_rate_hz' = " + format_number(control_rate_hz) +
                      ": must divide the simulation rate " + format_number(sim.rate_hz) + " Hz");
  }
  // A run logs every control tick (and sizes the log up front): an absurd duration must be
  // refused here, not end in a failed allocation or a run that never ends.
  const double ticks = duration_s * control_rate_hz;
  if (ticks > kMaxScenarioControlTicks) {
    throw ConfigError(source + ": 'duration_s' = " + format_number(duration_s) + " at " +
                      format_number(control_rate_hz) + " Hz is " + format_number(ticks) +
                      " control ticks: must be at most " + format_number(kMaxScenarioControlTicks) +
                      " (every tick is logged)");
  }
  require_in_range(source, "metrics.start_s", metrics_start_s, {0.0, duration_s, true, false});
  require_each_in_range(source, "disturbance.force_n", external_force_n, Range::closed(-1e5, 1e5));
  if (!trajectory) throw ConfigError(source + ": no trajectory");
  if (initial_state) {
    const InitialState& is = *initial_state;
    is.validate(source + ": initial_state");
    const double ground = sim.ground.height_m;
    if (is.on_ground && !sim.ground.enabled) {
      throw ConfigError(source +
                        ": 'initial_state.on_ground' = true needs a ground "
                        "(simulation.ground.enabled: true)");
    }
    if (is.on_ground && is.position_m && std::abs(is.position_m->z() - ground) > 1e-9) {
      throw ConfigError(source +
                        ": 'initial_state.position_m' z = " + format_number(is.position_m->z()) +
                        " with on_ground: true: must be the ground height " +
                        format_number(ground) + " m (or leave position_m out)");
    }
    if (!is.on_ground && sim.ground.enabled && is.position_m && is.position_m->z() < ground) {
      throw ConfigError(source +
                        ": 'initial_state.position_m' z = " + format_number(is.position_m->z()) +
                        ": must not be below the ground (z = " + format_number(ground) + " m)");
    }
  }
}

namespace {

// `trajectory: takeoff:` and `land:`, read from the trajectory mapping `tm`; their validate()
// names the fields "takeoff.speed_mps", so it is rethrown from tm.
TakeoffSettings takeoff_from_yaml(const detail::YamlMap& tm) {
  const detail::YamlMap m = tm.map("takeoff");
  TakeoffSettings t;
  detail::read_fields(m, TakeoffSettings::fields(), &t);
  m.finish();
  tm.validate_at(t, "trajectory");
  return t;
}

LandingSettings landing_from_yaml(const detail::YamlMap& tm) {
  const detail::YamlMap m = tm.map("land");
  LandingSettings l;
  detail::read_fields(m, LandingSettings::fields(), &l);
  m.finish();
  tm.validate_at(l, "trajectory");
  return l;
}

PidSettings pid_from_yaml(const detail::YamlMap& m) {
  PidSettings p;
  detail::read_fields(m, PidSettings::fields(), &p);
  m.finish();
  m.validate_at(p, "pid");
  return p;
}

// The fields the `lmpc:` and `nmpc:` sections hold (deadline_us is a key of `controller:`).
constexpr FieldFilter kInSection{0, kSettingControllerKey};

}  // namespace

void lmpc_from_yaml(const detail::YamlMap& m, LinearMpcSettings* settings) {
  detail::read_fields(m, LinearMpcSettings::fields(), settings, kInSection);
  m.finish();
  m.validate_at(*settings, "lmpc");
}

void nmpc_from_yaml(const detail::YamlMap& m, NonlinearMpcSettings* n) {
  // The cost's weights (each replaces the linear MPC's for the NMPC only), then the method.
  detail::read_fields(m, MpcCostSettings::fields(), n, {kSettingPerController, 0});
  detail::read_fields(m, NonlinearMpcSettings::method_fields(), n, kInSection);
  m.finish();
  m.validate_at(*n, "nmpc");
}

namespace {

void observer_from_yaml(const detail::YamlMap& m, Scenario* s) {
  s->observer_enabled = m.boolean_or("enabled", true);
  detail::read_fields(m, DisturbanceObserverSettings::fields(), &s->observer);
  detail::read_fields(m, ForceEngagementSettings::fields(), &s->engagement);
  if (m.has("integral")) {
    const detail::YamlMap im = m.map("integral");
    IntegralActionSettings& i = s->integral_action;
    i.enabled = true;  // giving the section turns it on, unless it says `enabled: false`
    detail::read_fields(im, IntegralActionSettings::fields(), &i);
    im.finish();
    im.validate_at(i, "observer.integral");
  }
  m.finish();
  m.validate_at(s->observer, "observer");
  m.validate_at(s->engagement, "observer");
}

// `initial_state:`: values only (InitialState::validate() holds the rules).
InitialState initial_state_from_yaml(const detail::YamlMap& m) {
  const Range any = Range::any();
  InitialState is;
  if (m.has("position_m")) is.position_m = m.vec3("position_m", any);
  if (m.has("velocity_mps")) is.velocity_mps = m.vec3("velocity_mps", any);
  if (m.has("attitude_deg")) {
    const Vec3 a = m.vec3("attitude_deg", any);
    is.attitude = EulerAngles{a[0] * kPi / 180.0, a[1] * kPi / 180.0, a[2] * kPi / 180.0};
  }
  is.on_ground = m.boolean_or("on_ground", false);
  m.finish();
  m.validate_at(is, "initial_state");
  return is;
}

std::string resolve(const std::string& base_dir, const std::string& file) {
  const std::filesystem::path p(file);
  if (p.is_absolute() || base_dir.empty()) return file;
  return (std::filesystem::path(base_dir) / p).lexically_normal().string();
}

// A reference the vehicle cannot reach because it is under the ground (outside a landing, whose
// reference aims below the ground on purpose): why, or empty. Sampled at the control ticks of a
// validated scenario (at most kMaxScenarioControlTicks).
std::string reference_below_ground(const Scenario& s) {
  if (!s.sim.ground.enabled) return "";
  const double ground_m = s.sim.ground.height_m;
  const long ticks = static_cast<long>(std::floor(s.duration_s * s.control_rate_hz));
  for (long k = 0; k <= ticks; ++k) {
    const double t = static_cast<double>(k) / s.control_rate_hz;
    if (s.trajectory->phase(t) == TrajectoryPhase::kLanding) continue;
    const double z = s.trajectory->sample(t).position_m.z();
    if (z < ground_m - 1e-9) {
      return "asks for a height below the ground: z = " + format_number(z) +
             " m at t = " + format_number(t) + " s, below the ground at " +
             format_number(ground_m) +
             " m (simulation.ground.height_m); allowed: at or above the ground, except while "
             "landing";
    }
  }
  return "";
}

Scenario scenario_from_map(const detail::YamlMap& m, const std::string& base_dir,
                           const std::string& default_name) {
  Scenario s;
  s.source = m.source();
  s.name = m.text_or("name", default_name);
  s.description = m.text_or("description", "");

  // vehicle: a file (relative to the scenario) or an inline mapping.
  if (!m.has("vehicle")) m.fail("vehicle", "is missing: give a vehicle file or an inline mapping");
  const YAML::Node vn = m.raw("vehicle");
  if (vn.IsScalar()) {
    // An error inside the vehicle file names that file; say which scenario asked for it.
    try {
      s.vehicle = load_vehicle_file(resolve(base_dir, vn.Scalar()));
    } catch (const ConfigError& e) {
      m.fail("vehicle", "= '" + vn.Scalar() + "': " + e.what());
    }
  } else {
    s.vehicle = vehicle_from_map(m.map("vehicle"));
  }

  const detail::YamlMap tm = m.map("trajectory");
  std::optional<TakeoffSettings> takeoff;
  std::optional<LandingSettings> land;
  if (tm.has("takeoff")) takeoff = takeoff_from_yaml(tm);
  if (tm.has("land")) land = landing_from_yaml(tm);
  s.trajectory = trajectory_from_yaml(tm, base_dir);
  if (const auto* step = dynamic_cast<const StepTrajectory*>(s.trajectory.get())) {
    int axis = 0;
    step->amplitude_m().cwiseAbs().maxCoeff(&axis);
    s.step = StepSpec{axis, step->step_time_s(), step->start_m()(axis),
                      step->start_m()(axis) + step->amplitude_m()(axis)};
  }

  // Values only: validate() below holds the ranges (rethrown at the field's line). A seed is
  // read as what its type holds, a non-negative whole number.
  s.duration_s = m.number("duration_s", Range::any());
  s.seed = static_cast<std::uint64_t>(m.integer_or("seed", 1, 0, detail::kAnyInt));
  s.control_rate_hz = m.number_or("control_rate_hz", s.control_rate_hz, Range::any());
  s.reference_preview = m.boolean_or("reference_preview", true);
  if (m.has("simulation")) s.sim = sim_from_yaml(m.map("simulation"), s.sim);
  if (m.has("realism")) s.sim.realism = realism_from_yaml(m);
  if (takeoff || land) {
    if (!s.sim.ground.enabled) {
      tm.fail(takeoff ? "takeoff" : "land", "needs a ground (simulation.ground.enabled: true)");
    }
    try {
      const auto mission =
          std::make_shared<MissionTrajectory>(s.trajectory, s.sim.ground.height_m, takeoff, land);
      // The step happens on the mission's clock, after the take-off.
      if (s.step) s.step->step_time_s += mission->mission_start_s();
      s.trajectory = mission;
    } catch (const ConfigError& e) {
      tm.fail(takeoff ? "takeoff" : "land", e.what());
    }
  }
  if (m.has("initial_state")) s.initial_state = initial_state_from_yaml(m.map("initial_state"));
  if (m.has("predictor")) {
    const detail::YamlMap pm = m.map("predictor");
    detail::read_fields(pm, StatePredictorSettings::fields(), &s.predictor);
    pm.finish();
    pm.validate_at(s.predictor, "predictor");
  }
  if (m.has("landing_detector")) {
    const detail::YamlMap lm = m.map("landing_detector");
    detail::read_fields(lm, LandDetectorSettings::fields(), &s.land_detector);
    lm.finish();
    lm.validate_at(s.land_detector, "landing_detector");
  }
  if (m.has("wind")) s.wind = wind_from_yaml(m.map("wind"));
  if (m.has("sensor")) s.sensor = sensor_from_yaml(m.map("sensor"));
  if (m.has("metrics")) {
    const detail::YamlMap mm = m.map("metrics");
    s.metrics_start_s = mm.number_or("start_s", 0.0, Range::any());  // < duration_s: validate()
    mm.finish();
  }
  if (m.has("safety")) {
    const detail::YamlMap sm = m.map("safety");
    detail::read_fields(sm, SafetyLimits::fields(), &s.safety);
    sm.finish();
    m.validate_at(s.safety, s.source);  // its fields are named "safety.max_tilt_deg"
  }
  if (m.has("observer")) observer_from_yaml(m.map("observer"), &s);
  if (m.has("disturbance")) {
    const detail::YamlMap dm = m.map("disturbance");
    s.external_force_n = dm.vec3_or("force_n", Vec3::Zero(), Range::any());
    dm.finish();
  }
  if (m.has("faults")) faults_from_yaml(m.map("faults"), &s);
  if (m.has("controller")) {
    const detail::YamlMap cm = m.map("controller");
    if (cm.has("pid")) s.pid = pid_from_yaml(cm.map("pid"));
    if (cm.has("lmpc")) lmpc_from_yaml(cm.map("lmpc"), &s.lmpc);
    s.nmpc = nonlinear_mpc_settings_from(s.lmpc);  // identical costs, as in the paper
    if (cm.has("nmpc")) nmpc_from_yaml(cm.map("nmpc"), &s.nmpc);
    if (cm.has("deadline_us")) {
      detail::read_fields(cm, LinearMpcSettings::fields(), &s.lmpc, {kSettingControllerKey, 0});
      s.nmpc.deadline_us = s.lmpc.deadline_us;
      cm.validate_at(s.lmpc, "lmpc");
    }
    detail::read_fields(cm, StaleStateWatchdogSettings::fields(), &s.watchdog);
    cm.validate_at(s.watchdog, "watchdog");
    if (cm.has("reference_governor")) {
      const detail::YamlMap gm = cm.map("reference_governor");
      detail::read_fields(gm, ReferenceGovernorSettings::fields(), &s.reference_governor);
      gm.finish();
      gm.validate_at(s.reference_governor, "reference_governor");
    }
    cm.finish();
  }
  m.finish();
  m.check_at(s.source, [&] { s.validate(); });
  const std::string below = reference_below_ground(s);
  if (!below.empty()) m.fail("trajectory", below);
  return s;
}

}  // namespace

namespace {

// The folder as an absolute path (so that a copy parsed again in another working directory
// finds the same files); left as it is if the working directory cannot be read.
std::string absolute_folder(const std::string& folder) {
  std::error_code ec;
  const std::filesystem::path abs = std::filesystem::absolute(folder.empty() ? "." : folder, ec);
  return ec ? folder : abs.lexically_normal().string();
}

}  // namespace

Scenario parse_scenario_yaml(const std::string& text, const std::string& source,
                             const std::string& base_dir) {
  Scenario s = scenario_from_map(detail::YamlMap::parse(text, source), base_dir,
                                 std::filesystem::path(source).stem().string());
  s.yaml_text = text;
  s.base_dir = absolute_folder(base_dir);
  return s;
}

Scenario with_realism_profile(Scenario scenario) {
  scenario.sim.realism.enabled = true;
  WindSettings& w = scenario.wind;
  const double horizontal_mps = Eigen::Vector2d(w.mean_mps.x(), w.mean_mps.y()).norm();
  if (w.turbulence_model == TurbulenceModel::kGaussMarkov && w.turbulence_intensity_mps > 0.0 &&
      horizontal_mps >= 0.5) {
    w.turbulence_intensity_mps = 0.0;
    w.turbulence_model = TurbulenceModel::kDryden;
    w.dryden_w20_mps = horizontal_mps;
    w.dryden_altitude_m = 1.0;
  }
  scenario.validate();
  return scenario;
}

Scenario load_scenario_file(const std::string& path) {
  const std::filesystem::path p(path);
  const std::string text = detail::read_text_file(path, "file");
  Scenario s = scenario_from_map(detail::YamlMap::parse(text, path), p.parent_path().string(),
                                 p.stem().string());
  s.yaml_text = text;
  s.base_dir = absolute_folder(p.parent_path().string());
  return s;
}

}  // namespace mavmpc
