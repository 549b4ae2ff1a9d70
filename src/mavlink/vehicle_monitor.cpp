#include "mavmpc/mavlink/vehicle_monitor.hpp"

#include <cstdio>

namespace mavmpc::mavlink {

bool is_offboard_mode(std::uint8_t autopilot, std::uint32_t custom_mode, bool position_setpoints) {
  if (autopilot == kMavAutopilotArdupilotmega) {
    return custom_mode == (position_setpoints ? kArduCopterGuided : kArduCopterGuidedNoGps);
  }
  return ((custom_mode >> kPx4MainModeShift) & 0xFF) == kPx4MainModeOffboard;
}

namespace {

// The name of a mode we know, or nullptr.
const char* known_mode_name(std::uint8_t autopilot, std::uint32_t m) {
  if (autopilot == kMavAutopilotArdupilotmega) {
    switch (m) {  // ArduCopter's mode numbers (ArduCopter/mode.h)
      case 0:
        return "STABILIZE";
      case 1:
        return "ACRO";
      case 2:
        return "ALT_HOLD";
      case 3:
        return "AUTO";
      case 4:
        return "GUIDED";
      case 5:
        return "LOITER";
      case 6:
        return "RTL";
      case 9:
        return "LAND";
      case 16:
        return "POSHOLD";
      case 17:
        return "BRAKE";
      case 20:
        return "GUIDED_NOGPS";
      default:
        return nullptr;
    }
  }
  switch ((m >> kPx4MainModeShift) & 0xFF) {  // PX4's custom main modes (px4_custom_mode.h)
    case 1:
      return "MANUAL";
    case 2:
      return "ALTCTL";
    case 3:
      return "POSCTL";
    case 4:
      return "AUTO";
    case 5:
      return "ACRO";
    case 6:
      return "OFFBOARD";
    case 7:
      return "STABILIZED";
    default:
      return nullptr;
  }
}

}  // namespace

ModeName mode_name(std::uint8_t autopilot, std::uint32_t custom_mode) {
  ModeName name;
  const char* known = known_mode_name(autopilot, custom_mode);
  if (known != nullptr) {
    std::snprintf(name.text.data(), name.text.size(), "%s", known);
  } else {
    std::snprintf(name.text.data(), name.text.size(), "mode %u",
                  static_cast<unsigned>(custom_mode));
  }
  return name;
}

std::string autopilot_name(std::uint8_t autopilot) {
  if (autopilot == kMavAutopilotPx4) return "PX4";
  if (autopilot == kMavAutopilotArdupilotmega) return "ArduPilot";
  return "autopilot " + std::to_string(autopilot);
}

bool VehicleMonitor::on_heartbeat(const Frame& f, const Heartbeat& hb, double now_s) {
  changed_ = false;
  if (!known_) {
    if (hb.autopilot == kMavAutopilotInvalid) return false;
    known_ = true;
    system_id_ = f.system_id;
    component_id_ = f.component_id;
    autopilot_ = hb.autopilot;
    type_ = hb.type;
    changed_ = true;
  } else if (!from_vehicle(f)) {
    return false;
  }
  const bool armed = (hb.base_mode & kMavModeFlagSafetyArmed) != 0;
  if (armed != armed_ || hb.custom_mode != mode_) changed_ = true;
  if (armed && !armed_) armed_since_s_ = now_s;
  armed_ = armed;
  mode_ = hb.custom_mode;
  return true;
}

}  // namespace mavmpc::mavlink
