#pragma once
/// \file What `mavmpc fly` decides each tick between its touchdown and the end of the flight:
/// when to ask for the disarm (ArduPilot refuses one until its own land detector agrees, about
/// 1 s after ours), when to ask again, and when the flight has ended (landed and disarmed, still
/// armed after the timeout, or the duration). A pure decision on what the vehicle reports, so it
/// is tested without a link (the session sends the command and ends the flight).

#include <cstdint>

#include "mavmpc/mavlink/command_sender.hpp"

namespace mavmpc::mavlink {

/// What the vehicle reports, and the time, at one tick after our touchdown.
struct AfterLandingState {
  double since_touchdown_s = 0.0;  ///< session time since our touchdown [s]
  double now_s = 0.0;              ///< session time [s]
  double flight_s = 0.0;           ///< reference time [s]
  bool armed = true;
  std::uint8_t landed_state = 0;   ///< MAV_LANDED_STATE of EXTENDED_SYS_STATE (0: not reported)
  bool reported_landed = false;    ///< the vehicle has reported on the ground since the touchdown
  bool land_mode_refused = false;  ///< the LAND mode we asked for was refused or not answered
  CommandOutcome disarm = CommandOutcome::kIdle;  ///< our disarm command so far
};

enum class AfterLandingEnd {
  kNotYet,      ///< keep sending idle set-points
  kDisarmed,    ///< landed and disarmed (exit 0)
  kStillArmed,  ///< with --arm, still armed after the disarm timeout (exit 4)
  kDuration,    ///< the duration ran out on the ground (without --arm: exit 0)
};

struct AfterLandingDecision {
  bool send_disarm = false;
  AfterLandingEnd end = AfterLandingEnd::kNotYet;
};

class DisarmAfterLanding {
 public:
  /// arm: `fly --arm` (we armed it, so we disarm it); disarm_timeout_s: how long after the
  /// first 0.5 s on the ground the vehicle may stay armed; duration_s: the reference duration.
  DisarmAfterLanding(bool arm, double disarm_timeout_s, double duration_s)
      : arm_(arm), disarm_timeout_s_(disarm_timeout_s), duration_s_(duration_s) {}

  /// With --arm a disarm 0.5 s after the touchdown, once the vehicle is down (it says so; or it
  /// never says and 1 s has passed; or LAND was refused and 1 s has passed); a refused or
  /// unanswered disarm is asked again each second, three times in all.
  AfterLandingDecision decide(const AfterLandingState& s) noexcept;

  int disarm_attempts() const { return attempts_; }

 private:
  bool arm_;
  double disarm_timeout_s_;
  double duration_s_;
  int attempts_ = 0;
  double last_disarm_s_ = 0.0;
};

}  // namespace mavmpc::mavlink
