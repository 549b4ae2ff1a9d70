#include "mavmpc/mavlink/disarm_after_landing.hpp"

#include "mavmpc/mavlink/messages.hpp"

namespace mavmpc::mavlink {

AfterLandingDecision DisarmAfterLanding::decide(const AfterLandingState& s) noexcept {
  AfterLandingDecision d;
  const double since = s.since_touchdown_s;
  // Without LAND, ArduPilot's land detector never confirms in GUIDED_NOGPS: disarm on ours.
  const bool vehicle_down = s.landed_state == kLandedStateOnGround ||
                            (s.landed_state == kLandedStateUndefined && since >= 1.0) ||
                            (s.land_mode_refused && since >= 1.0);
  const bool retry =
      (s.disarm == CommandOutcome::kRefused || s.disarm == CommandOutcome::kUnanswered) &&
      attempts_ < 3 && s.now_s - last_disarm_s_ >= 1.0;
  if (arm_ && since >= 0.5 && s.armed && vehicle_down &&
      (s.disarm == CommandOutcome::kIdle || retry)) {
    ++attempts_;
    last_disarm_s_ = s.now_s;
    d.send_disarm = true;
  }
  if (!s.armed && (s.reported_landed || s.landed_state == kLandedStateUndefined || since > 1.0)) {
    d.end = AfterLandingEnd::kDisarmed;
  } else if (arm_ && since > disarm_timeout_s_ + 0.5) {
    d.end = AfterLandingEnd::kStillArmed;  // still armed on the ground is not a finished flight
  } else if (s.flight_s >= duration_s_) {
    d.end = AfterLandingEnd::kDuration;
  }
  return d;
}

}  // namespace mavmpc::mavlink
