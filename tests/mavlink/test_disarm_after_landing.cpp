// The decision of `mavmpc fly` between its touchdown and the end (mavlink/disarm_after_landing):
// ArduPilot refuses a disarm until its own land detector agrees, so the disarm waits for the
// vehicle to be down, is asked again after a refusal, and a vehicle still armed is not a
// finished flight.
#include <gtest/gtest.h>

#include "mavmpc/mavlink/disarm_after_landing.hpp"
#include "mavmpc/mavlink/messages.hpp"

namespace mavmpc::mavlink {
namespace {

AfterLandingState on_ground_at(double since_s, std::uint8_t landed_state) {
  AfterLandingState s;
  s.since_touchdown_s = since_s;
  s.now_s = 100.0 + since_s;
  s.flight_s = 10.0 + since_s;
  s.landed_state = landed_state;
  return s;
}

TEST(DisarmAfterLanding, WaitsHalfASecondAndForTheVehicleToSayItIsDownThenDisarmsOnce) {
  DisarmAfterLanding d(true, 5.0, 60.0);
  EXPECT_FALSE(d.decide(on_ground_at(0.3, kLandedStateOnGround)).send_disarm);  // too soon
  EXPECT_FALSE(d.decide(on_ground_at(0.6, kLandedStateInAir)).send_disarm);     // not down yet
  AfterLandingState down = on_ground_at(0.7, kLandedStateOnGround);
  const AfterLandingDecision first = d.decide(down);
  EXPECT_TRUE(first.send_disarm);
  EXPECT_EQ(first.end, AfterLandingEnd::kNotYet);
  down.since_touchdown_s = 0.8;
  down.disarm = CommandOutcome::kPending;
  EXPECT_FALSE(d.decide(down).send_disarm);  // one at a time
  EXPECT_EQ(d.disarm_attempts(), 1);
}

TEST(DisarmAfterLanding, AVehicleThatNeverReportsItsLandedStateIsTakenAsDownAfterOneSecond) {
  DisarmAfterLanding d(true, 5.0, 60.0);
  EXPECT_FALSE(d.decide(on_ground_at(0.9, kLandedStateUndefined)).send_disarm);
  EXPECT_TRUE(d.decide(on_ground_at(1.0, kLandedStateUndefined)).send_disarm);
}

TEST(DisarmAfterLanding, ARefusedLandModeMeansDisarmingOnOurOwnDetectorAfterOneSecond) {
  DisarmAfterLanding d(true, 5.0, 60.0);
  AfterLandingState s = on_ground_at(1.0, kLandedStateInAir);  // GUIDED_NOGPS: it never says
  EXPECT_FALSE(d.decide(s).send_disarm);
  s.land_mode_refused = true;
  EXPECT_TRUE(d.decide(s).send_disarm);
}

TEST(DisarmAfterLanding, ARefusedDisarmIsAskedAgainEachSecondThreeTimesInAll) {
  DisarmAfterLanding d(true, 10.0, 60.0);
  AfterLandingState s = on_ground_at(0.5, kLandedStateOnGround);
  EXPECT_TRUE(d.decide(s).send_disarm);
  s.disarm = CommandOutcome::kRefused;
  int sent = 1;
  for (double t = 0.6; t < 8.0; t += 0.1) {
    s.since_touchdown_s = t;
    s.now_s = 100.0 + t;
    if (d.decide(s).send_disarm) {
      ++sent;
      EXPECT_NEAR(t, 0.5 + (sent - 1) * 1.0, 0.051) << "attempt " << sent;
    }
  }
  EXPECT_EQ(sent, 3);
  EXPECT_EQ(d.disarm_attempts(), 3);
}

TEST(DisarmAfterLanding, DisarmedEndsTheFlightStillArmedAfterTheTimeoutIsNotFinished) {
  DisarmAfterLanding d(true, 2.0, 60.0);
  AfterLandingState s = on_ground_at(0.8, kLandedStateInAir);
  s.armed = false;
  EXPECT_EQ(d.decide(s).end, AfterLandingEnd::kNotYet);  // disarmed in the air: not yet
  s.reported_landed = true;
  EXPECT_EQ(d.decide(s).end, AfterLandingEnd::kDisarmed);

  DisarmAfterLanding stuck(true, 2.0, 60.0);
  AfterLandingState armed = on_ground_at(2.4, kLandedStateOnGround);
  armed.disarm = CommandOutcome::kPending;
  EXPECT_EQ(stuck.decide(armed).end, AfterLandingEnd::kNotYet);
  armed.since_touchdown_s = 2.6;
  EXPECT_EQ(stuck.decide(armed).end, AfterLandingEnd::kStillArmed);
}

TEST(DisarmAfterLanding, WithoutArmItNeverDisarmsAndEndsAtTheDuration) {
  DisarmAfterLanding d(false, 2.0, 12.0);
  AfterLandingState s = on_ground_at(1.5, kLandedStateOnGround);
  const AfterLandingDecision before = d.decide(s);
  EXPECT_FALSE(before.send_disarm);
  EXPECT_EQ(before.end, AfterLandingEnd::kNotYet);
  s.since_touchdown_s = 5.0;  // past any disarm timeout: not ours to judge without --arm
  s.flight_s = 12.0;
  EXPECT_EQ(d.decide(s).end, AfterLandingEnd::kDuration);
}

}  // namespace
}  // namespace mavmpc::mavlink
