#include "experiment/faults_yaml.hpp"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "core/yaml_settings.hpp"
#include "mavmpc/experiment/faults.hpp"

namespace mavmpc {

// The `faults:` section (docs/faults.md). Sensor, wind and trajectory faults are folded into
// the scenario's own settings here; the rest is applied by the runner. Values only: the ranges
// are FaultSettings::validate()'s (and Gust::validate()'s), rethrown at the field's line.
void faults_from_yaml(const detail::YamlMap& m, Scenario* s) {
  FaultSettings& f = s->faults;
  if (m.has("odometry")) {
    const detail::YamlMap om = m.map("odometry");
    detail::read_fields(om, FaultSettings::odometry_fields(), &f);
    om.read_maps("gaps", &f.gaps, detail::read_required<OdometryGap>);
    om.read_maps("outliers", &f.outliers, detail::read_required<OdometryOutlier>);
    om.finish();
    s->sensor.latency_s += f.extra_latency_s;
    s->sensor.latency_jitter_s = f.latency_jitter_s;
  }
  if (m.has("model")) {
    const detail::YamlMap mm = m.map("model");
    detail::read_fields(mm, FaultSettings::model_fields(), &f);
    mm.finish();
  }
  if (m.has("gusts")) {
    for (const detail::YamlMap& g : m.maps("gusts")) {
      Gust gust;
      gust.start_s = g.number("start_s", Range::any());  // Gust::validate()'s ranges below
      gust.duration_s = g.number("duration_s", Range::any());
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
    f.rotor_failure = detail::read_required<RotorFailure>(rm);
    rm.finish();
  }
  if (m.has("reference_jump")) {
    const detail::YamlMap jm = m.map("reference_jump");
    f.reference_jump = detail::read_required<ReferenceJump>(jm);
    jm.finish();
    s->trajectory = with_reference_fault(s->trajectory, f);
  }
  if (m.has("assessment")) {
    const detail::YamlMap am = m.map("assessment");
    detail::read_fields(am, FaultAssessment::fields(), &f.assessment);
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
