#pragma once
/// \file What the vehicle says about itself: which system it is (its first flight-controller
/// HEARTBEAT), its autopilot, armed state and mode (HEARTBEAT, 0) and whether it is on the
/// ground (EXTENDED_SYS_STATE, 245). The flight decides what a change means.

#include <array>
#include <cstdint>
#include <string>

#include "mavmpc/mavlink/codec.hpp"
#include "mavmpc/mavlink/messages.hpp"

namespace mavmpc::mavlink {

/// The mode that takes our set-points: PX4 OFFBOARD (custom main mode 6), ArduCopter
/// GUIDED_NOGPS (20) for attitude set-points or GUIDED (4) for position set-points.
bool is_offboard_mode(std::uint8_t autopilot, std::uint32_t custom_mode, bool position_setpoints);
/// A mode's name, held in place so that naming one in the flight loop allocates nothing.
struct ModeName {
  std::array<char, 24> text{};
  const char* c_str() const { return text.data(); }
};
/// "GUIDED_NOGPS", "OFFBOARD", "LAND", ... or "mode N".
ModeName mode_name(std::uint8_t autopilot, std::uint32_t custom_mode);
/// "PX4", "ArduPilot" or "autopilot N".
std::string autopilot_name(std::uint8_t autopilot);

class VehicleMonitor {
 public:
  /// A HEARTBEAT. The first one of a flight controller (autopilot != INVALID, so not a ground
  /// station or another companion) fixes the vehicle; returns true if this heartbeat is the
  /// vehicle's (the first one included).
  bool on_heartbeat(const Frame& f, const Heartbeat& hb, double now_s);
  void on_extended_sys_state(const ExtendedSysState& m) { landed_state_ = m.landed_state; }
  bool from_vehicle(const Frame& f) const {
    return known_ && f.system_id == system_id_ && f.component_id == component_id_;
  }

  bool known() const { return known_; }
  std::uint8_t system_id() const { return system_id_; }
  std::uint8_t component_id() const { return component_id_; }
  std::uint8_t autopilot() const { return autopilot_; }
  std::uint8_t type() const { return type_; }
  bool armed() const { return armed_; }
  std::uint32_t mode() const { return mode_; }
  /// MAV_LANDED_STATE; kLandedStateUndefined until the vehicle sends EXTENDED_SYS_STATE.
  std::uint8_t landed_state() const { return landed_state_; }
  /// When armed() last became true [s].
  double armed_since_s() const { return armed_since_s_; }
  /// Did the last heartbeat change the armed state or the mode?
  bool changed() const { return changed_; }

 private:
  bool known_ = false;
  std::uint8_t system_id_ = 0, component_id_ = 0, autopilot_ = 0, type_ = 0;
  bool armed_ = false;
  bool changed_ = false;
  std::uint32_t mode_ = 0;
  std::uint8_t landed_state_ = kLandedStateUndefined;
  double armed_since_s_ = 0.0;
};

}  // namespace mavmpc::mavlink
