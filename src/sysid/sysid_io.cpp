// The outputs of an identification (declared in sysid/attitude_sysid.hpp): the vehicle-file
// snippet with confidence bounds, and the JSON of every figure of the fit.
#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "mavmpc/sysid/attitude_sysid.hpp"
#include "mavmpc/sysid/autopilot_log.hpp"

namespace mavmpc {

std::string attitude_model_yaml(const AttitudeIdentification& id) {
  auto line = [](const char* key, double value, double ci, const AxisFit& f, bool first) {
    char buf[256];
    std::snprintf(buf, sizeof(buf), "  %s: %.6g", key, value);
    std::string s = buf;
    s.resize(std::max<std::size_t>(s.size() + 1, 32), ' ');
    std::snprintf(buf, sizeof(buf), "# +- %.2g (95 %%)", ci);
    s += buf;
    if (first) {
      std::snprintf(buf, sizeof(buf), ", fit %.1f %%, delay %.3g s", f.fit_percent, f.delay_s);
      s += buf;
    }
    return s + "\n";
  };
  std::string source = id.source;
  std::replace(source.begin(), source.end(), '\n', ' ');
  std::string s = "# Identified by mavmpc sysid from " + source + "\n";
  s += "attitude_model:               # first-order closed-loop response, eq. (5)\n";
  s += line("roll_time_constant_s", id.roll.time_constant_s, id.roll.time_constant_ci95_s, id.roll,
            true);
  s += line("pitch_time_constant_s", id.pitch.time_constant_s, id.pitch.time_constant_ci95_s,
            id.pitch, true);
  s += line("roll_gain", id.roll.gain, id.roll.gain_ci95, id.roll, false);
  s += line("pitch_gain", id.pitch.gain, id.pitch.gain_ci95, id.pitch, false);
  // The vehicle-file delay key: the mean of the axes' fitted delays (0 when no delay was fitted),
  // used by the simulator and by the state predictor that compensates it.
  char buf[160];
  std::snprintf(buf, sizeof(buf), "  delay_s: %.6g", id.attitude_model().delay_s);
  std::string d = buf;
  d.resize(std::max<std::size_t>(d.size() + 1, 32), ' ');
  s += d + "# mean of the roll and pitch delays\n";
  return s;
}

std::string sysid_json(const AttitudeIdentification& id, const AutopilotAttitudeLog* log) {
  auto axis = [](const AxisFit& f) {
    nlohmann::json w = nlohmann::json::array();
    for (const SysidWarning& x : f.warnings) {
      w.push_back({{"kind", to_string(x.kind)}, {"message", x.message}});
    }
    return nlohmann::json{{"gain", f.gain},
                          {"time_constant_s", f.time_constant_s},
                          {"delay_s", f.delay_s},
                          {"gain_ci95", f.gain_ci95},
                          {"time_constant_ci95_s", f.time_constant_ci95_s},
                          {"delay_ci95_s", f.delay_ci95_s},
                          {"fit_percent", f.fit_percent},
                          {"rmse_rad", f.rmse_rad},
                          {"arx_gain", f.arx_gain},
                          {"arx_time_constant_s", f.arx_time_constant_s},
                          {"initial_angle_rad", f.initial_angle_rad},
                          {"condition_number", f.condition_number},
                          {"signal_to_noise", f.signal_to_noise},
                          {"iterations", f.iterations},
                          {"warnings", w}};
  };
  nlohmann::json j{{"source", id.source},         {"sample_time_s", id.sample_time_s},
                   {"samples", id.time_s.size()}, {"roll", axis(id.roll)},
                   {"pitch", axis(id.pitch)},     {"has_warnings", id.has_warnings()}};
  if (log != nullptr) {
    const auto optional = [](const std::optional<double>& v) {
      return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
    };
    const LoggedThrottleMap& t = log->throttle;
    j["log"] = {{"format", to_string(log->format)},
                {"command", log->command_signal},
                {"response", log->response_signal},
                {"segment_start_s", log->segment_start_s},
                {"segment_end_s", log->segment_end_s},
                {"segment", log->segment_reason},
                {"notes", log->notes},
                {"mavlink",
                 {{"hover_throttle", optional(t.hover_throttle)},
                  {"hover_throttle_parameter", t.hover_throttle_parameter},
                  {"thrust_curve_parameter", t.thrust_curve_parameter},
                  {"thrust_curve_value", optional(t.thrust_curve_value)},
                  {"thrust_model_factor", optional(t.thrust_model_factor)},
                  {"median_throttle", optional(t.median_throttle)},
                  {"throttle_signal", t.throttle_signal}}}};
  }
  return j.dump(2);
}

}  // namespace mavmpc
