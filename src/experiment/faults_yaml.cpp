#include "experiment/faults_yaml.hpp"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "mavmpc/experiment/faults.hpp"

namespace mavmpc {

// The `faults:` section (docs/faults.md). Sensor, wind and trajectory faults are folded into
// the scenario's own settings here; the rest is applied by the runner. Values only: the ranges
// are FaultSettings::validate()'s (and Gust::validate()'s), rethrown at the field's line.
void faults_from_yaml(const detail::YamlMap& m, Scenario* s) {
  const Range any = Range::any();
  FaultSettings& f = s->faults;
  if (m.has("odometry")) {
    const detail::YamlMap om = m.map("odometry");
    f.drop_probability = om.number_or("drop_probability", 0.0, any);
    om.read_maps("gaps", &f.gaps, [&](const detail::YamlMap& g) {
      OdometryGap gap;
      gap.start_s = g.number("start_s", any);
      gap.duration_s = g.number("duration_s", any);
      return gap;
    });
    f.extra_latency_s = om.number_or("extra_latency_s", 0.0, any);
    f.latency_jitter_s = om.number_or("latency_jitter_s", 0.0, any);
    om.read_maps("outliers", &f.outliers, [&](const detail::YamlMap& o) {
      OdometryOutlier out;
      out.time_s = o.number("time_s", any);
      out.offset_m = o.vec3("offset_m", any);
      return out;
    });
    om.finish();
    s->sensor.latency_s += f.extra_latency_s;
    s->sensor.latency_jitter_s = f.latency_jitter_s;
  }
  if (m.has("model")) {
    const detail::YamlMap mm = m.map("model");
    f.model_mass_scale = mm.number_or("mass_scale", 1.0, any);
    f.model_time_constant_scale = mm.number_or("time_constant_scale", 1.0, any);
    f.model_gain_scale = mm.number_or("gain_scale", 1.0, any);
    mm.finish();
  }
  if (m.has("gusts")) {
    for (const detail::YamlMap& g : m.maps("gusts")) {
      Gust gust;
      gust.start_s = g.number("start_s", any);
      gust.duration_s = g.number("duration_s", any);
      // Speed and direction are the file's way to give Gust::velocity_mps: their rules are the
      // reader's own.
      const double speed = g.number("speed_mps", Range::closed(0.0, 100.0));
      const Vec3 dir = g.vec3("direction", Range::closed(-1e3, 1e3));
      if (!(dir.norm() > 1e-6)) g.fail("direction", "must not be the zero vector");
      gust.velocity_mps = speed * dir.normalized();
      g.finish();
      g.check_at(s->source, [&] { gust.validate(s->source); });
      s->wind.gusts.push_back(gust);
      f.last_gust_end_s = std::max(f.last_gust_end_s, gust.start_s + gust.duration_s);
    }
  }
  if (m.has("rotor_failure")) {
    const detail::YamlMap rm = m.map("rotor_failure");
    RotorFailure r;
    r.time_s = rm.number("time_s", any);
    r.rotor_index = rm.integer("rotor", -detail::kAnyInt, detail::kAnyInt);
    r.detection_delay_s = rm.number_or("detection_delay_s", 0.0, any);
    rm.finish();
    f.rotor_failure = r;
  }
  if (m.has("reference_jump")) {
    const detail::YamlMap jm = m.map("reference_jump");
    ReferenceJump j;
    j.time_s = jm.number("time_s", any);
    j.offset_m = jm.vec3("offset_m", any);
    jm.finish();
    f.reference_jump = j;
    s->trajectory = with_reference_fault(s->trajectory, f);
  }
  if (m.has("assessment")) {
    const detail::YamlMap am = m.map("assessment");
    FaultAssessment& a = f.assessment;
    a.max_error_m = am.number_or("max_error_m", a.max_error_m, any);
    a.recovery_band_m = am.number_or("recovery_band_m", a.recovery_band_m, any);
    if (am.has("recovery_from_s")) a.recovery_from_s = am.number("recovery_from_s", any);
    am.finish();
  }
  if (m.has("expect")) {
    const detail::YamlMap em = m.map("expect");
    if (em.has("outcomes")) {
      f.expected_outcomes.clear();
      const YAML::Node list = em.raw("outcomes");
      if (!list.IsSequence() || list.size() == 0) {
        em.fail("outcomes", "must be a non-empty list of " + enum_words(kFaultOutcomeNames));
      }
      for (const YAML::Node& n : list) {
        const std::string o = n.IsScalar() ? n.Scalar() : "";
        const std::optional<FaultOutcome> outcome = enum_from_name(kFaultOutcomeNames, o);
        if (!outcome) {
          em.fail("outcomes", "= '" + o + "': allowed: " + enum_words(kFaultOutcomeNames));
        }
        f.expected_outcomes.push_back(*outcome);
      }
    }
    em.read_maps("known_issues", &f.known_issues, [](const detail::YamlMap& km) {
      KnownFaultIssue k;
      k.controller = km.text("controller");
      k.outcome = km.enum_choice("outcome", kFaultOutcomeNames);
      k.note = km.text("note");
      return k;
    });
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
  // FaultSettings::validate() names its fields "<source>: faults: 'odometry.drop_probability'".
  const int rotors = static_cast<int>(s->vehicle.rotors.size());
  m.check_at(s->source + ": faults", [&] { f.validate(s->source, rotors); });
}

}  // namespace mavmpc
