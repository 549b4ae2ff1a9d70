#include "mavmpc/experiment/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/yaml_map.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/trajectory/mission_trajectory.hpp"
#include "mavmpc/trajectory/step_trajectory.hpp"
#include "model/vehicle_yaml.hpp"
#include "sim/sim_yaml.hpp"
#include "trajectory/trajectory_yaml.hpp"

namespace mavmpc {

void SafetyLimits::validate(const std::string& where) const {
  require_in_range(where, "safety.max_position_error_m", max_position_error_m,
                   Range::open_closed(0.0, 1e4));
  require_in_range(where, "safety.max_tilt_deg", max_tilt_rad * 180.0 / kPi,
                   Range::open_closed(0.0, 180.0));
  require_in_range(where, "safety.max_altitude_loss_m", max_altitude_loss_m,
                   Range::open_closed(0.0, 1e4));
}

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
  if (!trajectory) throw ConfigError(source + ": no trajectory");
  if (initial_state) {
    const InitialState& is = *initial_state;
    const double ground = sim.ground.height_m;
    if (is.on_ground && !sim.ground.enabled) {
      throw ConfigError(source + ": 'initial_state.on_ground' = true needs a ground "
                        "(simulation.ground.enabled: true)");
    }
    if (is.on_ground && is.position_m && std::abs(is.position_m->z() - ground) > 1e-9) {
      throw ConfigError(source + ": 'initial_state.position_m' z = " +
                        format_number(is.position_m->z()) +
                        " with on_ground: true: must be the ground height " +
                        format_number(ground) + " m (or leave position_m out)");
    }
    if (!is.on_ground && sim.ground.enabled && is.position_m && is.position_m->z() < ground) {
      throw ConfigError(source + ": 'initial_state.position_m' z = " +
                        format_number(is.position_m->z()) + ": must not be below the ground (z = " +
                        format_number(ground) + " m)");
    }
  }
}

namespace {

TakeoffSettings takeoff_from_yaml(const detail::YamlMap& m) {
  TakeoffSettings t;
  t.speed_mps = m.number_or("speed_mps", t.speed_mps, Range::open_closed(0.0, 5.0));
  t.acceleration_mps2 =
      m.number_or("acceleration_mps2", t.acceleration_mps2, Range::open_closed(0.0, 5.0));
  t.hold_s = m.number_or("hold_s", t.hold_s, Range::closed(0.0, 60.0));
  m.finish();
  return t;
}

LandingSettings landing_from_yaml(const detail::YamlMap& m) {
  LandingSettings l;
  l.speed_mps = m.number_or("speed_mps", l.speed_mps, Range::open_closed(0.0, 2.0));
  l.acceleration_mps2 =
      m.number_or("acceleration_mps2", l.acceleration_mps2, Range::open_closed(0.0, 5.0));
  l.hold_s = m.number_or("hold_s", l.hold_s, Range::closed(0.0, 60.0));
  l.below_ground_m = m.number_or("below_ground_m", l.below_ground_m, Range::open_closed(0.0, 1.0));
  m.finish();
  return l;
}

PidSettings pid_from_yaml(const detail::YamlMap& m) {
  PidSettings p;
  p.position_p = m.vec3_or("position_p", p.position_p, Range::closed(0.0, 1e3));
  p.velocity_p = m.vec3_or("velocity_p", p.velocity_p, Range::open_closed(0.0, 1e3));
  p.velocity_i = m.vec3_or("velocity_i", p.velocity_i, Range::closed(0.0, 1e3));
  p.velocity_d = m.vec3_or("velocity_d", p.velocity_d, Range::closed(0.0, 1e3));
  p.integral_limit_mps2 =
      m.vec3_or("integral_limit_mps2", p.integral_limit_mps2, Range::closed(0.0, 1e3));
  p.max_horizontal_speed_mps = m.number_or("max_horizontal_speed_mps", p.max_horizontal_speed_mps,
                                           Range::open_closed(0.0, 100.0));
  p.max_vertical_speed_mps = m.number_or("max_vertical_speed_mps", p.max_vertical_speed_mps,
                                         Range::open_closed(0.0, 100.0));
  p.tilt_max_rad = m.angle_deg_or("tilt_max_deg", p.tilt_max_rad, {0.0, 90.0, false, false});
  p.yaw_p = m.number_or("yaw_p", p.yaw_p, Range::closed(0.0, 100.0));
  p.use_feedforward = m.boolean_or("use_feedforward", p.use_feedforward);
  m.finish();
  return p;
}

QpMethod qp_method_from_yaml(const detail::YamlMap& m, QpMethod current) {
  const std::string def = to_string(current);
  const std::string v = m.choice_or("qp_method", def, {"auto", "condensed", "riccati"});
  return v == "auto" ? QpMethod::kAuto : v == "condensed" ? QpMethod::kCondensed : QpMethod::kRiccati;
}

LinearMpcSettings lmpc_from_yaml(const detail::YamlMap& m) {
  LinearMpcSettings l;
  l.horizon_steps = m.integer_or("horizon_steps", l.horizon_steps, 1, 200);
  l.dt_s = m.number_or("dt_s", l.dt_s, Range::open_closed(0.0, 1.0));
  l.q_position = m.vec3_or("q_position", l.q_position, Range::closed(0.0, 1e8));
  l.q_velocity = m.vec3_or("q_velocity", l.q_velocity, Range::closed(0.0, 1e8));
  if (m.has("q_attitude")) {
    const std::vector<double> q = m.numbers("q_attitude", 2, 2, Range::closed(0.0, 1e8));
    l.q_attitude = Eigen::Vector2d(q[0], q[1]);
  }
  l.r_command = m.vec3_or("r_command", l.r_command, Range::open_closed(0.0, 1e8));
  l.r_delta_command = m.vec3_or("r_delta_command", l.r_delta_command, Range::closed(0.0, 1e8));
  l.yaw_gain_per_s = m.number_or("yaw_gain_per_s", l.yaw_gain_per_s, Range::closed(0.0, 100.0));
  l.qp_max_iterations = m.integer_or("qp_max_iterations", l.qp_max_iterations, 0, 10000);
  l.qp_tolerance = m.number_or("qp_tolerance", l.qp_tolerance, Range::open_closed(0.0, 1e-3));
  l.qp_method = qp_method_from_yaml(m, l.qp_method);
  m.finish();
  return l;
}

// The method settings, and optionally the NMPC's own cost. By default the horizon and the weights
// come from the linear MPC's section (identical costs, as in the paper); a weight given here
// replaces that one weight for the NMPC only (the per-controller ablation, docs/sweeps.md).
void nmpc_from_yaml(const detail::YamlMap& m, NonlinearMpcSettings* n) {
  n->q_position = m.vec3_or("q_position", n->q_position, Range::non_negative());
  n->q_velocity = m.vec3_or("q_velocity", n->q_velocity, Range::non_negative());
  if (m.has("q_attitude")) {
    const std::vector<double> q = m.numbers("q_attitude", 2, 2, Range::non_negative());
    n->q_attitude = Eigen::Vector2d(q[0], q[1]);
  }
  n->r_command = m.vec3_or("r_command", n->r_command, Range::positive());
  n->r_delta_command = m.vec3_or("r_delta_command", n->r_delta_command, Range::non_negative());
  const std::string integrator = m.choice_or("integrator", "rk4", {"rk4", "gauss_legendre4"});
  n->integrator = integrator == "rk4" ? IntegratorType::kRk4 : IntegratorType::kGaussLegendre4;
  n->integrator_substeps = m.integer_or("integrator_substeps", n->integrator_substeps, 1, 100);
  n->sqp_iterations = m.integer_or("sqp_iterations", n->sqp_iterations, 1, 1000);
  n->sqp_converge = m.boolean_or("sqp_converge", n->sqp_converge);
  n->sqp_step_tolerance =
      m.number_or("sqp_step_tolerance", n->sqp_step_tolerance, Range::open_closed(0.0, 1.0));
  n->qp_max_iterations = m.integer_or("qp_max_iterations", n->qp_max_iterations, 0, 10000);
  n->qp_tolerance = m.number_or("qp_tolerance", n->qp_tolerance, Range::open_closed(0.0, 1e-3));
  n->trust_region_angle_rad = m.number_or("trust_region_angle_rad", n->trust_region_angle_rad,
                                          Range::open_closed(0.0, 3.0));
  n->qp_method = qp_method_from_yaml(m, n->qp_method);
  m.finish();
}

void observer_from_yaml(const detail::YamlMap& m, Scenario* s) {
  DisturbanceObserverSettings& o = s->observer;
  s->observer_enabled = m.boolean_or("enabled", true);
  o.position_noise_m =
      m.number_or("position_noise_m", o.position_noise_m, Range::open_closed(0.0, 10.0));
  o.velocity_noise_mps =
      m.number_or("velocity_noise_mps", o.velocity_noise_mps, Range::open_closed(0.0, 10.0));
  o.attitude_noise_rad =
      m.number_or("attitude_noise_rad", o.attitude_noise_rad, Range::open_closed(0.0, 1.0));
  o.position_process_noise =
      m.number_or("position_process_noise", o.position_process_noise, Range::open_closed(0.0, 1e3));
  o.velocity_process_noise =
      m.number_or("velocity_process_noise", o.velocity_process_noise, Range::open_closed(0.0, 1e3));
  o.attitude_process_noise =
      m.number_or("attitude_process_noise", o.attitude_process_noise, Range::open_closed(0.0, 1e3));
  o.force_random_walk_n =
      m.number_or("force_random_walk_n", o.force_random_walk_n, Range::open_closed(0.0, 1e4));
  o.initial_force_std_n =
      m.number_or("initial_force_std_n", o.initial_force_std_n, Range::open_closed(0.0, 1e4));
  o.max_force_n = m.number_or("max_force_n", o.max_force_n, Range::open_closed(0.0, 1e5));
  o.max_gap_s = m.number_or("max_gap_s", o.max_gap_s, Range::open_closed(0.0, 1e4));
  o.outlier_gate_sigma =
      m.number_or("outlier_gate_sigma", o.outlier_gate_sigma, Range::closed(0.0, 1e3));
  o.outlier_max_consecutive =
      m.integer_or("outlier_max_consecutive", o.outlier_max_consecutive, 1, 1000);
  o.calibration_duration_s =
      m.number_or("calibration_duration_s", o.calibration_duration_s, Range::closed(0.0, 1e4));
  o.force_offset_n = m.vec3_or("force_offset_n", o.force_offset_n, Range::closed(-1e5, 1e5));
  s->engagement.ramp_s =
      m.number_or("engagement_ramp_s", s->engagement.ramp_s, Range::closed(0.0, 10.0));
  s->engagement.pass_sigma =
      m.number_or("engagement_pass_sigma", s->engagement.pass_sigma, Range::closed(0.0, 100.0));
  if (m.has("integral")) {
    const detail::YamlMap im = m.map("integral");
    IntegralActionSettings& i = s->integral_action;
    i.enabled = im.boolean_or("enabled", true);
    i.gain_per_s2 = im.number_or("gain_per_s2", i.gain_per_s2, Range::closed(0.0, 1e3));
    i.ball_radius_m = im.number_or("ball_radius_m", i.ball_radius_m, Range::open_closed(0.0, 1e3));
    i.limit_n = im.number_or("limit_n", i.limit_n, Range::closed(0.0, 1e5));
    im.finish();
  }
  m.finish();
}

// The `faults:` section (docs/faults.md). Sensor, wind and trajectory faults are folded into
// the scenario's own settings here; the rest is applied by the runner.
void faults_from_yaml(const detail::YamlMap& m, Scenario* s) {
  FaultSettings& f = s->faults;
  if (m.has("odometry")) {
    const detail::YamlMap om = m.map("odometry");
    f.drop_probability = om.number_or("drop_probability", 0.0, {0.0, 1.0, true, false});
    if (om.has("gaps")) {
      for (const detail::YamlMap& g : om.maps("gaps")) {
        OdometryGap gap;
        gap.start_s = g.number("start_s", Range::closed(0.0, 1e6));
        gap.duration_s = g.number("duration_s", Range::open_closed(0.0, 1e4));
        g.finish();
        f.gaps.push_back(gap);
      }
    }
    f.extra_latency_s = om.number_or("extra_latency_s", 0.0, Range::closed(0.0, 1.0));
    f.latency_jitter_s = om.number_or("latency_jitter_s", 0.0, Range::closed(0.0, 1.0));
    if (om.has("outliers")) {
      for (const detail::YamlMap& o : om.maps("outliers")) {
        OdometryOutlier out;
        out.time_s = o.number("time_s", Range::closed(0.0, 1e6));
        out.offset_m = o.vec3("offset_m", Range::closed(-1e3, 1e3));
        o.finish();
        f.outliers.push_back(out);
      }
    }
    om.finish();
    s->sensor.latency_s += f.extra_latency_s;
    s->sensor.latency_jitter_s = f.latency_jitter_s;
  }
  if (m.has("model")) {
    const detail::YamlMap mm = m.map("model");
    f.model_mass_scale = mm.number_or("mass_scale", 1.0, Range::closed(0.5, 2.0));
    f.model_time_constant_scale = mm.number_or("time_constant_scale", 1.0, Range::closed(0.5, 2.0));
    f.model_gain_scale = mm.number_or("gain_scale", 1.0, Range::closed(0.5, 2.0));
    mm.finish();
  }
  if (m.has("gusts")) {
    for (const detail::YamlMap& g : m.maps("gusts")) {
      Gust gust;
      gust.start_s = g.number("start_s", Range::closed(0.0, 1e6));
      gust.duration_s = g.number("duration_s", Range::open_closed(0.0, 1e6));
      const double speed = g.number("speed_mps", Range::closed(0.0, 100.0));
      const Vec3 dir = g.vec3("direction", Range::closed(-1e3, 1e3));
      if (!(dir.norm() > 1e-6)) g.fail("direction", "must not be the zero vector");
      gust.velocity_mps = speed * dir.normalized();
      g.finish();
      s->wind.gusts.push_back(gust);
      f.last_gust_end_s = std::max(f.last_gust_end_s, gust.start_s + gust.duration_s);
    }
  }
  if (m.has("rotor_failure")) {
    const detail::YamlMap rm = m.map("rotor_failure");
    RotorFailure r;
    r.time_s = rm.number("time_s", Range::closed(0.0, 1e6));
    r.rotor_index = rm.integer("rotor", 0, static_cast<int>(s->vehicle.rotors.size()) - 1);
    r.detection_delay_s = rm.number_or("detection_delay_s", 0.0, Range::closed(0.0, 10.0));
    rm.finish();
    f.rotor_failure = r;
  }
  if (m.has("reference_jump")) {
    const detail::YamlMap jm = m.map("reference_jump");
    ReferenceJump j;
    j.time_s = jm.number("time_s", Range::closed(0.0, 1e6));
    j.offset_m = jm.vec3("offset_m", Range::closed(-1e3, 1e3));
    jm.finish();
    f.reference_jump = j;
    s->trajectory = with_reference_fault(s->trajectory, f);
  }
  if (m.has("assessment")) {
    const detail::YamlMap am = m.map("assessment");
    FaultAssessment& a = f.assessment;
    a.max_error_m = am.number_or("max_error_m", a.max_error_m, Range::open_closed(0.0, 1e4));
    a.recovery_band_m =
        am.number_or("recovery_band_m", a.recovery_band_m, Range::open_closed(0.0, 1e4));
    if (am.has("recovery_from_s")) {
      a.recovery_from_s = am.number("recovery_from_s", Range::closed(0.0, 1e6));
    }
    am.finish();
  }
  if (m.has("expect")) {
    const detail::YamlMap em = m.map("expect");
    if (em.has("outcomes")) {
      f.expected_outcomes.clear();
      const YAML::Node list = em.raw("outcomes");
      if (!list.IsSequence() || list.size() == 0) {
        em.fail("outcomes", "must be a non-empty list of survived, degraded, crashed");
      }
      for (const YAML::Node& n : list) {
        const std::string o = n.IsScalar() ? n.Scalar() : "";
        if (o == "survived") {
          f.expected_outcomes.push_back(FaultOutcome::kSurvived);
        } else if (o == "degraded") {
          f.expected_outcomes.push_back(FaultOutcome::kDegraded);
        } else if (o == "crashed") {
          f.expected_outcomes.push_back(FaultOutcome::kCrashed);
        } else {
          em.fail("outcomes", "= '" + o + "': allowed: survived, degraded, crashed");
        }
      }
    }
    if (em.has("known_issues")) {
      for (const detail::YamlMap& km : em.maps("known_issues")) {
        KnownFaultIssue k;
        k.controller = km.text("controller");
        const std::string o = km.choice("outcome", {"survived", "degraded", "crashed"});
        k.outcome = o == "survived"   ? FaultOutcome::kSurvived
                    : o == "degraded" ? FaultOutcome::kDegraded
                                      : FaultOutcome::kCrashed;
        k.note = km.text("note");
        km.finish();
        f.known_issues.push_back(k);
      }
    }
    if (em.has("events")) {
      const YAML::Node list = em.raw("events");
      const std::vector<std::string> allowed = {
          "stale_state",     "deadline",         "invalid_input",    "solver_failed",
          "iteration_limit", "odometry_outlier", "reference_limited"};
      if (!list.IsSequence()) em.fail("events", "must be a list");
      for (const YAML::Node& n : list) {
        const std::string e = n.IsScalar() ? n.Scalar() : "";
        if (std::find(allowed.begin(), allowed.end(), e) == allowed.end()) {
          std::string a;
          for (const std::string& x : allowed) a += (a.empty() ? "" : ", ") + x;
          em.fail("events", "= '" + e + "': allowed: " + a);
        }
        f.expected_events.push_back(e);
      }
    }
    em.finish();
  }
  m.finish();
}

// `initial_state:`. On the ground the vehicle rests level: a velocity or a tilt is contradictory.
InitialState initial_state_from_yaml(const detail::YamlMap& m) {
  InitialState is;
  if (m.has("position_m")) is.position_m = m.vec3("position_m", Range::closed(-1e5, 1e5));
  if (m.has("velocity_mps")) is.velocity_mps = m.vec3("velocity_mps", Range::closed(-100, 100));
  if (m.has("attitude_deg")) {
    const std::vector<double> a = m.numbers("attitude_deg", 3, 3, Range::closed(-180.0, 180.0));
    if (std::abs(a[1]) >= 90.0) m.fail("attitude_deg", "pitch = " + format_number(a[1]) +
                                                           " deg: must be in (-90, 90)");
    is.attitude = EulerAngles{a[0] * kPi / 180.0, a[1] * kPi / 180.0, a[2] * kPi / 180.0};
  }
  is.on_ground = m.boolean_or("on_ground", false);
  if (is.on_ground && is.velocity_mps && is.velocity_mps->norm() > 0.0) {
    m.fail("velocity_mps", "must be zero (or left out) with on_ground: true");
  }
  if (is.on_ground && is.attitude && (is.attitude->roll_rad != 0.0 || is.attitude->pitch_rad != 0.0)) {
    m.fail("attitude_deg", "roll and pitch must be 0 with on_ground: true (only the yaw is free)");
  }
  m.finish();
  return is;
}

std::string resolve(const std::string& base_dir, const std::string& file) {
  const std::filesystem::path p(file);
  if (p.is_absolute() || base_dir.empty()) return file;
  return (std::filesystem::path(base_dir) / p).lexically_normal().string();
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
  if (tm.has("takeoff")) takeoff = takeoff_from_yaml(tm.map("takeoff"));
  if (tm.has("land")) land = landing_from_yaml(tm.map("land"));
  s.trajectory = trajectory_from_yaml(tm, base_dir);
  if (const auto* step = dynamic_cast<const StepTrajectory*>(s.trajectory.get())) {
    int axis = 0;
    step->amplitude_m().cwiseAbs().maxCoeff(&axis);
    s.step = StepSpec{axis, step->step_time_s(), step->start_m()(axis),
                      step->start_m()(axis) + step->amplitude_m()(axis)};
  }

  s.duration_s = m.number("duration_s", scenario_duration_range());
  s.seed =
      static_cast<std::uint64_t>(m.integer_or("seed", 1, 0, static_cast<int>(kMaxScenarioSeed)));
  s.control_rate_hz =
      m.number_or("control_rate_hz", s.control_rate_hz, Range::open_closed(0.0, 1e5));
  s.reference_preview = m.boolean_or("reference_preview", true);
  if (m.has("simulation")) s.sim = sim_from_yaml(m.map("simulation"), s.sim);
  if (takeoff || land) {
    if (takeoff && s.step) tm.fail("takeoff", "cannot precede a step trajectory (step metrics)");
    if (!s.sim.ground.enabled) {
      tm.fail(takeoff ? "takeoff" : "land", "needs a ground (simulation.ground.enabled: true)");
    }
    try {
      s.trajectory = std::make_shared<MissionTrajectory>(s.trajectory, s.sim.ground.height_m,
                                                         takeoff, land);
    } catch (const ConfigError& e) {
      tm.fail(takeoff ? "takeoff" : "land", e.what());
    }
  }
  if (m.has("initial_state")) s.initial_state = initial_state_from_yaml(m.map("initial_state"));
  if (m.has("predictor")) {
    const detail::YamlMap pm = m.map("predictor");
    s.predictor.enabled = pm.boolean_or("enabled", s.predictor.enabled);
    s.predictor.max_prediction_s = pm.number_or("max_prediction_s", s.predictor.max_prediction_s,
                                                Range::open_closed(0.0, 1.0));
    pm.finish();
  }
  if (m.has("landing_detector")) {
    const detail::YamlMap lm = m.map("landing_detector");
    LandDetectorSettings& l = s.land_detector;
    l.max_vertical_speed_mps =
        lm.number_or("max_vertical_speed_mps", l.max_vertical_speed_mps, Range::positive());
    l.min_reference_below_m =
        lm.number_or("min_reference_below_m", l.min_reference_below_m, Range::positive());
    l.hold_s = lm.number_or("hold_s", l.hold_s, Range::open_closed(0.0, 10.0));
    lm.finish();
  }
  if (m.has("wind")) s.wind = wind_from_yaml(m.map("wind"));
  if (m.has("sensor")) s.sensor = sensor_from_yaml(m.map("sensor"));
  if (m.has("metrics")) {
    const detail::YamlMap mm = m.map("metrics");
    s.metrics_start_s = mm.number_or("start_s", 0.0, Range::closed(0.0, 1e6));
    mm.finish();
  }
  if (m.has("safety")) {
    const detail::YamlMap sm = m.map("safety");
    s.safety.max_position_error_m = sm.number_or(
        "max_position_error_m", s.safety.max_position_error_m, Range::open_closed(0.0, 1e4));
    s.safety.max_tilt_rad =
        sm.angle_deg_or("max_tilt_deg", s.safety.max_tilt_rad, Range::open_closed(0.0, 180.0));
    s.safety.max_altitude_loss_m = sm.number_or("max_altitude_loss_m", s.safety.max_altitude_loss_m,
                                                Range::open_closed(0.0, 1e4));
    if (sm.has("min_altitude_m")) {
      s.safety.min_altitude_m = sm.number("min_altitude_m", Range::closed(-1e4, 1e4));
    }
    sm.finish();
  }
  if (m.has("observer")) observer_from_yaml(m.map("observer"), &s);
  if (m.has("disturbance")) {
    const detail::YamlMap dm = m.map("disturbance");
    s.external_force_n = dm.vec3_or("force_n", Vec3::Zero(), Range::closed(-1e5, 1e5));
    dm.finish();
  }
  if (m.has("faults")) faults_from_yaml(m.map("faults"), &s);
  if (m.has("controller")) {
    const detail::YamlMap cm = m.map("controller");
    if (cm.has("pid")) s.pid = pid_from_yaml(cm.map("pid"));
    if (cm.has("lmpc")) s.lmpc = lmpc_from_yaml(cm.map("lmpc"));
    s.nmpc = nonlinear_mpc_settings_from(s.lmpc);  // identical costs, as in the paper
    if (cm.has("nmpc")) nmpc_from_yaml(cm.map("nmpc"), &s.nmpc);
    if (cm.has("deadline_us")) {
      s.lmpc.deadline_us = cm.number("deadline_us", Range::closed(0.0, 1e6));
      s.nmpc.deadline_us = s.lmpc.deadline_us;
    }
    s.watchdog.timeout_s =
        cm.number_or("stale_state_timeout_s", s.watchdog.timeout_s, Range::open_closed(0.0, 10.0));
    if (cm.has("reference_governor")) {
      const detail::YamlMap gm = cm.map("reference_governor");
      ReferenceGovernorSettings& g = s.reference_governor;
      g.enabled = gm.boolean_or("enabled", g.enabled);
      g.max_position_error_m = gm.number_or("max_position_error_m", g.max_position_error_m,
                                            Range::open_closed(0.0, 1000.0));
      g.infeasible_thrust_ratio = gm.number_or("infeasible_thrust_ratio", g.infeasible_thrust_ratio,
                                               Range::closed(1.0, 100.0));
      gm.finish();
    }
    cm.finish();
  }
  m.finish();
  s.validate();
  return s;
}

}  // namespace

Scenario parse_scenario_yaml(const std::string& text, const std::string& source,
                             const std::string& base_dir) {
  return scenario_from_map(detail::YamlMap::parse(text, source), base_dir,
                           std::filesystem::path(source).stem().string());
}

Scenario load_scenario_file(const std::string& path) {
  const std::filesystem::path p(path);
  return scenario_from_map(detail::YamlMap::load_file(path), p.parent_path().string(),
                           p.stem().string());
}

}  // namespace mavmpc
