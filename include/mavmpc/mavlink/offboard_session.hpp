#pragma once
/// \file `mavmpc fly`: the outer loop on an on-board computer, talking MAVLink v2 to the
/// vehicle's autopilot (PX4 or ArduPilot). State in (ODOMETRY, else LOCAL_POSITION_NED +
/// ATTITUDE_QUATERNION), the scenario's controller behind its watchdog and governor, the
/// disturbance observer, and SET_ATTITUDE_TARGET out; heartbeats, stream requests, clock sync
/// (TIMESYNC), optional arming and mode switch, and the link failsafes.

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mavmpc/control/controller.hpp"
#include "mavmpc/experiment/closed_loop.hpp"
#include "mavmpc/experiment/metrics.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "mavmpc/mavlink/link.hpp"

namespace mavmpc::mavlink {

struct OffboardSettings {
  double duration_s = 10.0;  ///< reference time flown, from the first odometry [s]
  bool arm = false;          ///< arm the vehicle once set-points stream
  bool offboard = false;     ///< ask for offboard (PX4) / GUIDED_NOGPS (ArduPilot) mode
  double heartbeat_timeout_s = 10.0;  ///< wait this long for the vehicle's heartbeat [s]
  double odometry_timeout_s = 5.0;    ///< and then this long for its first state [s]
  /// Nothing heard from the vehicle for this long: stop commanding (the autopilot's own
  /// offboard-loss failsafe takes over) [s]. Must exceed the watchdog's stale-state timeout.
  double link_timeout_s = 1.0;
  double shutdown_hover_s = 1.0;  ///< level hover set-points sent before stopping [s]
  /// Set-points streamed before arming and the mode switch [s]: PX4 needs a live stream (> 2 Hz)
  /// to accept offboard; until then the vehicle is in its own hold mode, so keep this short.
  double stream_before_mode_s = 0.1;
  void validate() const;
};

/// Why the session ended; the CLI maps it to an exit code.
enum class OffboardEnd {
  kDuration,        ///< flew the whole duration (exit 0)
  kInterrupted,     ///< SIGINT/SIGTERM (exit 130)
  kLinkLost,        ///< nothing from the vehicle for link_timeout_s (exit 3)
  kNoHeartbeat,     ///< no vehicle heartbeat in time (exit 3)
  kNoOdometry,      ///< no state from the vehicle in time (exit 3)
  kCommandRefused,  ///< arming or the mode switch was refused or not acknowledged (exit 4)
  kSafetyLimit,     ///< the estimate left the scenario's safety limits (exit 1)
};
const char* to_string(OffboardEnd e);

struct OffboardReport {
  RunResult run;  ///< ticks and summary; "truth" is the vehicle's own estimate here
  OffboardEnd end = OffboardEnd::kDuration;
  std::string end_detail;
  LinkStats link;
  std::uint8_t vehicle_system_id = 0;
  std::uint8_t vehicle_component_id = 0;
  std::uint8_t vehicle_autopilot = 0;
  bool clock_synchronised = false;  ///< a TIMESYNC answer gave the vehicle's clock offset
  TimingStats odometry_age_ms;      ///< age of each odometry message on arrival [ms]
  TimingStats loop_latency_us;      ///< odometry arrival -> set-point sent [us]
  int odometry_gaps = 0;            ///< times the state went stale (watchdog) and came back
  std::vector<std::string> events;  ///< what happened, time-stamped, in order
};

/// Runs the session until its end. The controller should be make_controller()'s (watchdog and
/// governor around it). on_event (may be empty) receives each event line as it happens; stop is
/// polled every iteration (set it from a signal handler). Never throws once started; the
/// control path allocates nothing (the tick log is reserved up front).
OffboardReport fly_offboard(const Scenario& scenario, Controller& controller, MavlinkLink& link,
                            const OffboardSettings& settings, const std::atomic<bool>& stop,
                            const std::function<void(const std::string&)>& on_event);

}  // namespace mavmpc::mavlink
