#include "sim/sim_yaml.hpp"

#include "mavmpc/core/config_error.hpp"

namespace mavmpc {

WindSettings wind_from_yaml(const detail::YamlMap& m) {
  WindSettings w;
  w.mean_mps = m.vec3_or("mean_mps", w.mean_mps, Range::closed(-100.0, 100.0));
  w.turbulence_intensity_mps =
      m.number_or("turbulence_intensity_mps", w.turbulence_intensity_mps, Range::closed(0.0, 50.0));
  w.turbulence_correlation_time_s =
      m.number_or("turbulence_correlation_time_s", w.turbulence_correlation_time_s,
                  Range::open_closed(0.0, 1e4));
  if (m.has("gusts")) {
    for (const detail::YamlMap& g : m.maps("gusts")) {
      Gust gust;
      gust.start_s = g.number("start_s", Range::closed(0.0, 1e6));
      gust.duration_s = g.number("duration_s", Range::open_closed(0.0, 1e6));
      gust.velocity_mps = g.vec3("velocity_mps", Range::closed(-100.0, 100.0));
      g.finish();
      w.gusts.push_back(gust);
    }
  }
  m.finish();
  w.validate(m.source());
  return w;
}

OdometrySettings sensor_from_yaml(const detail::YamlMap& m) {
  OdometrySettings s;
  s.rate_hz = m.number_or("rate_hz", s.rate_hz, Range::open_closed(0.0, 10000.0));
  s.latency_s = m.number_or("latency_s", s.latency_s, Range::closed(0.0, 1.0));
  s.latency_jitter_s = m.number_or("latency_jitter_s", s.latency_jitter_s, Range::closed(0.0, 1.0));
  s.position_noise_m =
      m.number_or("position_noise_m", s.position_noise_m, Range::closed(0.0, 10.0));
  s.velocity_noise_mps =
      m.number_or("velocity_noise_mps", s.velocity_noise_mps, Range::closed(0.0, 10.0));
  s.attitude_noise_rad =
      m.number_or("attitude_noise_rad", s.attitude_noise_rad, Range::closed(0.0, 1.0));
  s.body_rate_noise_radps =
      m.number_or("body_rate_noise_radps", s.body_rate_noise_radps, Range::closed(0.0, 10.0));
  s.position_bias_m = m.vec3_or("position_bias_m", s.position_bias_m, Range::closed(-100.0, 100.0));
  s.velocity_bias_mps =
      m.vec3_or("velocity_bias_mps", s.velocity_bias_mps, Range::closed(-10.0, 10.0));
  s.attitude_bias_rad =
      m.vec3_or("attitude_bias_rad", s.attitude_bias_rad, Range::closed(-kPi, kPi));
  s.body_rate_bias_radps =
      m.vec3_or("body_rate_bias_radps", s.body_rate_bias_radps, Range::closed(-10.0, 10.0));
  m.finish();
  s.validate(m.source());
  return s;
}

SimSettings sim_from_yaml(const detail::YamlMap& m, const SimSettings& base) {
  SimSettings s = base;
  s.rate_hz = m.number_or("rate_hz", s.rate_hz, Range::closed(10.0, 100000.0));
  s.command_delay_s = m.number_or("command_delay_s", s.command_delay_s, Range::closed(0.0, 0.5));
  if (m.has("ground")) {
    const detail::YamlMap g = m.map("ground");
    GroundSettings& gs = s.ground;
    gs.enabled = g.boolean_or("enabled", gs.enabled);
    gs.height_m = g.number_or("height_m", gs.height_m, Range::closed(-1e4, 1e4));
    gs.friction = g.number_or("friction", gs.friction, Range::closed(0.0, 10.0));
    gs.max_touchdown_speed_mps =
        g.number_or("max_touchdown_speed_mps", gs.max_touchdown_speed_mps, Range::positive());
    gs.max_touchdown_tilt_rad = g.angle_deg_or("max_touchdown_tilt_deg", gs.max_touchdown_tilt_rad,
                                               Range::open_closed(0.0, 90.0));
    g.finish();
  }
  m.finish();
  s.validate(m.source());
  return s;
}

}  // namespace mavmpc
