// The one safety monitor of `mavmpc run` and `mavmpc fly` (flight/safety_monitor.hpp): each
// limit ends the flight with its reason, in a fixed order; the sink count and the altitude-loss
// bound start only once the vehicle has reached the reference height.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mavmpc/flight/safety_monitor.hpp"

namespace mavmpc {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;

VehicleState at(double x, double y, double z) {
  VehicleState s;
  s.position_m = Vec3(x, y, z);
  return s;
}

ReferencePoint reference_at(double z) {
  ReferencePoint r;
  r.position_m = Vec3(0, 0, z);
  return r;
}

SafetyLimits limits() {
  SafetyLimits l;
  l.max_position_error_m = 2.0;
  l.max_tilt_rad = 60.0 * kPi / 180.0;
  l.max_sink_m = 0.2;
  l.max_altitude_loss_m = 1.0;
  return l;
}

TEST(SafetyMonitor, WithinTheLimitsSaysNothingAndCountsNoSink) {
  SafetyMonitor m(limits());
  m.start(1.0, 1.0);
  m.note_reference(reference_at(1.0));
  EXPECT_THAT(m.check(0.5, at(1.9, 0.0, 0.85), Vec3(0, 0, 1), true), IsEmpty());
  EXPECT_EQ(m.sink_ticks(), 0);
}

TEST(SafetyMonitor, LeavingTheBoxNamesTheDistanceTheLimitAndTheTimeUnlessTheBoxIsOff) {
  SafetyMonitor m(limits());
  m.start(1.0, 1.0);
  const VehicleState far = at(2.5, 0.0, 1.0);
  EXPECT_EQ(m.check(3.0, far, Vec3(0, 0, 1), true),
            "left the safety box: 2.5 m from the reference (limit safety.max_position_error_m = "
            "2 m) at t = 3.00 s");
  EXPECT_THAT(m.check(3.0, far, Vec3(0, 0, 1), false), IsEmpty());  // landing: no box
}

TEST(SafetyMonitor, ATiltBeyondTheLimitIsAFlipAndComesBeforeTheBox) {
  SafetyMonitor m(limits());
  m.start(1.0, 1.0);
  VehicleState s = at(5.0, 0.0, 1.0);  // outside the box as well
  s.attitude = quaternion_from_euler({70.0 * kPi / 180.0, 0.0, 0.0});
  EXPECT_EQ(m.check(1.25, s, Vec3(0, 0, 1), true),
            "flipped: tilt 70.0 deg (limit 60.0 deg) at t = 1.25 s");
}

TEST(SafetyMonitor, ANonFiniteStateComesFirst) {
  SafetyMonitor m(limits());
  m.start(1.0, 1.0);
  VehicleState s = at(std::numeric_limits<double>::quiet_NaN(), 0.0, 1.0);
  EXPECT_EQ(m.check(2.0, s, Vec3(0, 0, 1), true), "non-finite vehicle state at t = 2.00 s");
}

TEST(SafetyMonitor, SinkingIsCountedThenLosingTheLimitEndsTheFlight) {
  SafetyMonitor m(limits());
  m.start(2.0, 2.0);
  m.note_reference(reference_at(1.5));  // the lowest reference so far is 1.5 m
  m.note_reference(reference_at(3.0));
  EXPECT_THAT(m.check(1.0, at(0, 0, 1.4), Vec3(0, 0, 3), false), IsEmpty());  // 0.1 m: within
  EXPECT_THAT(m.check(1.1, at(0, 0, 1.2), Vec3(0, 0, 3), false), IsEmpty());  // 0.3 m: a sink
  EXPECT_EQ(m.sink_ticks(), 1);
  EXPECT_NEAR(m.max_sink_m(), 0.3, 1e-12);
  EXPECT_THAT(m.check(1.2, at(0, 0, 0.4), Vec3(0, 0, 3), false),
              HasSubstr("lost altitude: z = 0.400 m is 1.100 m below the lowest reference height "
                        "1.500 m (limit safety.max_altitude_loss_m = 1 m) at t = 1.20 s"));
  EXPECT_EQ(m.sink_ticks(), 2);
}

TEST(SafetyMonitor, AClimbFromTheGroundIsNotALossUntilTheReferenceHeightIsReached) {
  SafetyMonitor m(limits());
  m.start(2.0, 0.0);  // on the ground, 2 m below the reference
  m.note_reference(reference_at(2.0));
  EXPECT_THAT(m.check(0.5, at(0, 0, 0.5), Vec3(0, 0, 2), false), IsEmpty());
  EXPECT_EQ(m.sink_ticks(), 0);
  EXPECT_THAT(m.check(1.0, at(0, 0, 1.9), Vec3(0, 0, 2), false), IsEmpty());  // reached
  EXPECT_THAT(m.check(1.5, at(0, 0, 0.9), Vec3(0, 0, 2), false), HasSubstr("lost altitude"));
  m.start(2.0, 0.0);  // a new flight starts the count afresh
  EXPECT_EQ(m.sink_ticks(), 0);
}

TEST(SafetyMonitor, TheFloorIsCrossedInTheAirOrByAnUnplannedTouchdownOnGroundAtOrBelowIt) {
  SafetyLimits l = limits();
  l.min_altitude_m = 0.0;
  SafetyMonitor m(l);
  m.start(0.0, 0.0);
  // 0.4 mm below the floor prints with the digits that tell it from the floor.
  EXPECT_EQ(m.check(0.7, at(0, 0, -0.0004), Vec3::Zero(), true),
            "hit the ground (z = -0.0004 m, below safety.min_altitude_m = 0 m) at t = 0.70 s");
  EXPECT_THAT(m.check(0.8, at(0, 0, 0.0), Vec3::Zero(), true, 0.0),
              HasSubstr("hit the ground (z = 0 m"));
  EXPECT_THAT(m.check(0.8, at(0, 0, 0.5), Vec3(0, 0, 0.5), true, 0.5), IsEmpty());  // a roof
}

}  // namespace
}  // namespace mavmpc
