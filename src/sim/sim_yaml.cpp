#include "sim/sim_yaml.hpp"

#include "core/yaml_settings.hpp"
#include "mavmpc/core/config_error.hpp"

namespace mavmpc {

// Values only: every range is the settings type's validate(), rethrown at the field's line.

WindSettings wind_from_yaml(const detail::YamlMap& m) {
  WindSettings w;
  detail::read_fields(m, WindSettings::fields(), &w);
  m.read_maps("gusts", &w.gusts, detail::read_required<Gust>);
  m.finish();
  m.validate_at(w, m.source());
  return w;
}

OdometrySettings sensor_from_yaml(const detail::YamlMap& m) {
  OdometrySettings s;
  detail::read_fields(m, OdometrySettings::fields(), &s);
  m.finish();
  m.validate_at(s, m.source());
  return s;
}

SimSettings sim_from_yaml(const detail::YamlMap& m, const SimSettings& base) {
  SimSettings s = base;
  detail::read_fields(m, SimSettings::fields(), &s);
  if (m.has("ground")) {
    const detail::YamlMap g = m.map("ground");
    detail::read_fields(g, GroundSettings::fields(), &s.ground);
    g.finish();
  }
  m.finish();
  m.validate_at(s, m.source());
  return s;
}

namespace {

// The optional sub-mapping `key` of m: the fields of its table, each kept when not given.
template <class S, class Fields>
void read_section(const detail::YamlMap& m, const char* key, const Fields& fields, S* s) {
  if (!m.has(key)) return;
  const detail::YamlMap sub = m.map(key);
  detail::read_fields(sub, fields, s);
  sub.finish();
}

}  // namespace

RealismSettings realism_from_yaml(const detail::YamlMap& top) {
  const detail::YamlMap m = top.map("realism");
  RealismSettings r;
  detail::read_fields(m, RealismSettings::fields(), &r);
  read_section(m, "estimator_error", EstimatorErrorSettings::fields(), &r.estimator_error);
  read_section(m, "vibration", VibrationSettings::fields(), &r.vibration);
  read_section(m, "motor_noise", MotorNoiseSettings::fields(), &r.motor_noise);
  m.finish();
  top.validate_at(r, top.source());  // its fields are named "realism.vibration.rotating_mass_kg"
  return r;
}

}  // namespace mavmpc
