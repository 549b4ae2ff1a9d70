#include "mavmpc/mavlink/autopilot_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace mavmpc::mavlink {
namespace {

std::string param_name(const std::array<char, 16>& id) {
  return std::string(id.data(), strnlen(id.data(), id.size()));
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.4g", v);
  return text;
}

}  // namespace

ParameterCheck::ParameterCheck(std::uint8_t autopilot,
                               const std::optional<ThrottleMapSettings>& map,
                               bool position_setpoints)
    : autopilot_(autopilot), map_(map) {
  if (position_setpoints) return;  // the autopilot's own controllers use its own parameters
  if (autopilot == kMavAutopilotArdupilotmega) {
    names_ = {"GUID_OPTIONS", "ATC_ANGLE_BOOST", "MOT_THST_HOVER", "MOT_THST_EXPO"};
  } else if (autopilot == kMavAutopilotPx4) {
    names_ = {"MPC_THR_HOVER"};
  }
}

bool ParameterCheck::on_value(const ParamValue& m) {
  const std::string name = param_name(m.param_id);
  if (std::find(names_.begin(), names_.end(), name) == names_.end()) return false;
  double value = m.param_value;
  // PX4 sends integers bytewise in the float (MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE);
  // ArduPilot casts them (PARAM_ENCODE_C_CAST).
  if (autopilot_ == kMavAutopilotPx4 && m.param_type == kParamTypeInt32) {
    std::int32_t i = 0;
    std::memcpy(&i, &m.param_value, sizeof(i));
    value = i;
  }
  for (auto& [n, v] : values_) {
    if (n == name) {
      v = value;
      return true;
    }
  }
  values_.emplace_back(name, value);
  return true;
}

std::vector<std::string> ParameterCheck::missing() const {
  std::vector<std::string> out;
  for (const std::string& n : names_) {
    const bool have =
        std::any_of(values_.begin(), values_.end(), [&](const auto& p) { return p.first == n; });
    if (!have) out.push_back(n);
  }
  return out;
}

std::vector<ParameterFinding> ParameterCheck::findings() const {
  std::vector<ParameterFinding> out;
  for (const auto& [name, value] : values_) {
    ParameterFinding f{name, value, false, ""};
    if (name == "GUID_OPTIONS") {
      const auto bits = static_cast<long>(std::lround(value));
      if ((bits & 8) == 0) {
        f.refuse = true;
        f.text = "GUID_OPTIONS = " + number(value) +
                 ": bit 3 (8, 'SetAttitudeTarget interprets Thrust As Thrust') is not set, so "
                 "ArduPilot reads our thrust as a climb rate and ignores the set-points' "
                 "thrust; set GUID_OPTIONS to " +
                 number(static_cast<double>(bits | 8)) + " (config/ardupilot/mavmpc.parm)";
      }
    } else if (name == "ATC_ANGLE_BOOST") {
      if (value != 0.0) {
        f.refuse = true;
        f.text = "ATC_ANGLE_BOOST = " + number(value) +
                 ": ArduPilot divides our thrust by cos(tilt), which the controllers already "
                 "did (eq. 9): set ATC_ANGLE_BOOST to 0 (config/ardupilot/mavmpc.parm)";
      }
    } else if ((name == "MOT_THST_HOVER" || name == "MPC_THR_HOVER") && map_) {
      const double file = map_->hover_throttle;
      if (std::abs(value - file) > 0.2 * file) {
        f.text = name + " = " + number(value) +
                 " (the autopilot's learnt hover throttle) but "
                 "the vehicle file's mavlink.hover_throttle is " +
                 number(file) +
                 ": the observer takes the difference as a vertical force; update the file";
      }
    } else if (name == "MOT_THST_EXPO" && map_) {
      if (map_->thrust_model_factor != 0.0) {
        f.text = "MOT_THST_EXPO = " + number(value) +
                 ": ArduPilot linearises its thrust curve itself, so the vehicle file's "
                 "mavlink.thrust_model_factor should be 0 (it is " +
                 number(map_->thrust_model_factor) + ")";
      }
    }
    out.push_back(f);
  }
  return out;
}

ParamRequestRead ParameterCheck::request(const std::string& name, std::uint8_t system,
                                         std::uint8_t component) {
  ParamRequestRead r;
  r.param_index = -1;
  r.target_system = system;
  r.target_component = component;
  std::copy_n(name.begin(), std::min(name.size(), r.param_id.size()), r.param_id.begin());
  return r;
}

}  // namespace mavmpc::mavlink
