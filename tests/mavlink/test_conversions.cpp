// ENU/FLU <-> NED/FRD, the throttle map, and the state and command messages built from them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/mavlink/conversions.hpp"
#include "mavmpc/mavlink/ned_frames.hpp"
#include "mavmpc/mavlink/throttle_map.hpp"
#include "mavmpc/model/vehicle_params.hpp"

namespace mavmpc::mavlink {
namespace {

TEST(NedFrames, WorldAndBodyAxes) {
  // East 1, north 2, up 3 is north 2, east 1, down -3.
  EXPECT_TRUE(ned_from_enu(Vec3(1, 2, 3)).isApprox(Vec3(2, 1, -3)));
  EXPECT_TRUE(enu_from_ned(Vec3(2, 1, -3)).isApprox(Vec3(1, 2, 3)));
  // Front 1, left 2, up 3 is front 1, right -2, down -3.
  EXPECT_TRUE(frd_from_flu(Vec3(1, 2, 3)).isApprox(Vec3(1, -2, -3)));
  EXPECT_TRUE(flu_from_frd(Vec3(1, -2, -3)).isApprox(Vec3(1, 2, 3)));
}

TEST(NedFrames, HeadingFromEastBecomesHeadingFromNorth) {
  EXPECT_NEAR(ned_yaw_from_enu(0.0), kPi / 2, 1e-12);   // facing east
  EXPECT_NEAR(ned_yaw_from_enu(kPi / 2), 0.0, 1e-12);   // facing north
  EXPECT_NEAR(ned_yaw_from_enu(kPi), -kPi / 2, 1e-12);  // facing west
  EXPECT_NEAR(enu_yaw_from_ned(ned_yaw_from_enu(0.3)), 0.3, 1e-12);
}

TEST(NedFrames, AttitudeMapsEveryBodyAxisToTheSamePhysicalDirection) {
  for (double roll : {-0.7, 0.0, 0.4}) {
    for (double pitch : {-0.5, 0.0, 0.6}) {
      for (double yaw : {-2.5, 0.0, 1.1}) {
        const Quat q_enu = quaternion_from_euler({roll, pitch, yaw});
        const Quat q_ned = ned_frd_from_enu_flu(q_enu);
        // Body front, left and up in ENU equal body front, -right and -down in NED.
        for (int axis = 0; axis < 3; ++axis) {
          const Vec3 b = Vec3::Unit(axis);
          const Vec3 world_enu = q_enu * b;
          const Vec3 world_ned = q_ned * frd_from_flu(b);
          EXPECT_TRUE(ned_from_enu(world_enu).isApprox(world_ned, 1e-12));
        }
        EXPECT_TRUE(enu_flu_from_ned_frd(q_ned).isApprox(q_enu, 1e-12) ||
                    enu_flu_from_ned_frd(q_ned).coeffs().isApprox(-q_enu.coeffs(), 1e-12));
        // Roll stays roll; pitch changes sign (nose down is +pitch about FLU's left axis and
        // -pitch about FRD's right axis); heading becomes pi/2 - yaw.
        const EulerAngles e = euler_from_quaternion(q_ned);
        EXPECT_NEAR(e.roll_rad, roll, 1e-9);
        EXPECT_NEAR(e.pitch_rad, -pitch, 1e-9);
        EXPECT_NEAR(wrap_angle(e.yaw_rad - ned_yaw_from_enu(yaw)), 0.0, 1e-9);
      }
    }
  }
}

ThrottleMapSettings settings(double hover, double factor) {
  ThrottleMapSettings s;
  s.hover_throttle = hover;
  s.thrust_model_factor = factor;
  return s;
}

TEST(ThrottleMap, HoverThrottleGivesHoverThrustAndTheMapInverts) {
  for (double f : {0.0, 0.3, 1.0}) {
    const ThrottleMap map(settings(0.45, f), 33.55);
    EXPECT_NEAR(map.thrust_from_throttle(0.45), 33.55, 1e-9) << f;
    EXPECT_NEAR(map.throttle_from_thrust(33.55), 0.45, 1e-9) << f;
    EXPECT_NEAR(map.thrust_from_throttle(1.0), map.full_thrust_n(), 1e-9);
    for (double u = 0.0; u <= 1.0; u += 0.05) {
      EXPECT_NEAR(map.throttle_from_thrust(map.thrust_from_throttle(u)), u, 1e-9) << f;
    }
  }
  // f = 1: thrust grows with the square of the throttle; full thrust = hover / u_h^2.
  const ThrottleMap quadratic(settings(0.5, 1.0), 10.0);
  EXPECT_NEAR(quadratic.full_thrust_n(), 40.0, 1e-12);
  EXPECT_NEAR(quadratic.thrust_from_throttle(0.25), 2.5, 1e-12);
  // f = 0: linear.
  const ThrottleMap linear(settings(0.5, 0.0), 10.0);
  EXPECT_NEAR(linear.thrust_from_throttle(0.25), 5.0, 1e-12);
}

TEST(ThrottleMap, ClampsAndNeverReturnsNan) {
  const ThrottleMap map(settings(0.6, 0.5), 30.0);
  EXPECT_EQ(map.throttle_from_thrust(-5.0), 0.0);
  EXPECT_EQ(map.throttle_from_thrust(1e9), 1.0);
  EXPECT_EQ(map.throttle_from_thrust(std::nan("")), 0.0);
  EXPECT_EQ(map.thrust_from_throttle(std::nan("")), 0.0);
  EXPECT_NEAR(map.thrust_from_throttle(2.0), map.full_thrust_n(), 1e-12);
}

TEST(ThrottleMap, RefusesHoverThrottleOutsideItsRange) {
  EXPECT_THROW(ThrottleMap(settings(0.97, 0.0), 30.0), ConfigError);
  EXPECT_THROW(ThrottleMap(settings(0.5, 1.5), 30.0), ConfigError);
  try {
    VehicleParams v = neo_hexacopter();
    v.mavlink = settings(0.01, 0.0);
    v.validate("neo.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mavlink.hover_throttle"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("neo.yaml"), std::string::npos);
  }
}

TEST(VehicleFile, ReadsTheMavlinkSectionStrictly) {
  const VehicleParams neo =
      load_vehicle_file(std::string(MAVMPC_SOURCE_DIR) + "/config/vehicles/neo.yaml");
  ASSERT_TRUE(neo.mavlink.has_value());
  // The shipped map is the simulator's physics: hover throttle^2 x full thrust = m g.
  EXPECT_NEAR(neo.mavlink->hover_throttle * neo.mavlink->hover_throttle * neo.max_rotor_thrust_n(),
              neo.hover_thrust_n(), 0.01 * neo.hover_thrust_n());
  EXPECT_EQ(neo.mavlink->thrust_model_factor, 1.0);
}

TEST(StateMessages, OdometryRoundTripsThroughNedWithBodyVelocity) {
  VehicleState s;
  s.position_m = Vec3(1.0, -2.0, 3.5);
  s.velocity_mps = Vec3(0.5, 1.5, -0.25);
  s.attitude = quaternion_from_euler({0.2, -0.3, 2.0});
  s.body_rate_radps = Vec3(0.1, -0.2, 0.3);
  const Odometry m = odometry_from_state(s, 1234);
  EXPECT_EQ(m.frame_id, kFrameLocalNed);
  EXPECT_EQ(m.child_frame_id, kFrameBodyFrd);
  EXPECT_NEAR(m.x, -2.0, 1e-6);  // north
  EXPECT_NEAR(m.y, 1.0, 1e-6);   // east
  EXPECT_NEAR(m.z, -3.5, 1e-6);  // down
  VehicleState back;
  ASSERT_TRUE(state_from_odometry(m, 7.0, &back));
  EXPECT_EQ(back.time_s, 7.0);
  EXPECT_TRUE(back.position_m.isApprox(s.position_m, 1e-6));
  EXPECT_TRUE(back.velocity_mps.isApprox(s.velocity_mps, 1e-6));
  EXPECT_LT(back.attitude.angularDistance(s.attitude), 1e-6);
  EXPECT_TRUE(back.body_rate_radps.isApprox(s.body_rate_radps, 1e-6));
  // A world-frame velocity (child frame = LOCAL_NED) is taken as it is.
  Odometry w = m;
  w.child_frame_id = kFrameLocalNed;
  const Vec3 v_ned = ned_from_enu(s.velocity_mps);
  w.vx = static_cast<float>(v_ned.x());
  w.vy = static_cast<float>(v_ned.y());
  w.vz = static_cast<float>(v_ned.z());
  ASSERT_TRUE(state_from_odometry(w, 7.0, &back));
  EXPECT_TRUE(back.velocity_mps.isApprox(s.velocity_mps, 1e-6));
}

TEST(StateMessages, RefusesUnknownFramesAndBadNumbers) {
  VehicleState out;
  Odometry m = odometry_from_state(VehicleState{}, 0);
  m.frame_id = 0;  // MAV_FRAME_GLOBAL
  EXPECT_FALSE(state_from_odometry(m, 0.0, &out));
  m = odometry_from_state(VehicleState{}, 0);
  m.x = std::nanf("");
  EXPECT_FALSE(state_from_odometry(m, 0.0, &out));
  m = odometry_from_state(VehicleState{}, 0);
  m.q = {2, 0, 0, 0};
  EXPECT_FALSE(state_from_odometry(m, 0.0, &out));
}

TEST(StateMessages, RefusesOdometryItsEstimatorMarksAsFailed) {
  // common.xml, ODOMETRY.quality: -1 = odometry has failed, 0 = unknown/unset, 1 = worst,
  // 100 = best. A failed estimate is not a state; an unset quality (PX4 and older senders send
  // 0) and any quality from 1 to 100 are taken; a number outside the definition is refused.
  VehicleState s;
  s.position_m = Vec3(1.0, -2.0, 3.5);
  Odometry m = odometry_from_state(s, 0);
  VehicleState out;
  for (const int quality : {0, 1, 50, 100}) {
    m.quality = static_cast<std::int8_t>(quality);
    out = VehicleState{};
    EXPECT_TRUE(state_from_odometry(m, 1.0, &out)) << quality;
    EXPECT_TRUE(out.position_m.isApprox(s.position_m, 1e-6)) << quality;
  }
  for (const int quality : {-1, -2, -128, 101, 127}) {
    m.quality = static_cast<std::int8_t>(quality);
    out = VehicleState{};
    EXPECT_FALSE(state_from_odometry(m, 1.0, &out)) << quality;
    EXPECT_TRUE(out.position_m.isZero()) << "a refused message leaves the state alone";
  }
}

TEST(StateMessages, PositionAndAttitudeMessagesGiveTheSameState) {
  VehicleState s;
  s.position_m = Vec3(4, 5, 6);
  s.velocity_mps = Vec3(-1, 0.5, 0.2);
  s.attitude = quaternion_from_euler({-0.1, 0.25, -1.0});
  const Odometry o = odometry_from_state(s, 0);
  LocalPositionNed p;
  const Vec3 pn = ned_from_enu(s.position_m);
  const Vec3 vn = ned_from_enu(s.velocity_mps);
  p.x = static_cast<float>(pn.x());
  p.y = static_cast<float>(pn.y());
  p.z = static_cast<float>(pn.z());
  p.vx = static_cast<float>(vn.x());
  p.vy = static_cast<float>(vn.y());
  p.vz = static_cast<float>(vn.z());
  AttitudeQuaternion a;
  a.q1 = o.q[0];
  a.q2 = o.q[1];
  a.q3 = o.q[2];
  a.q4 = o.q[3];
  VehicleState back;
  ASSERT_TRUE(state_from_position_attitude(p, a, 1.0, &back));
  EXPECT_TRUE(back.position_m.isApprox(s.position_m, 1e-6));
  EXPECT_TRUE(back.velocity_mps.isApprox(s.velocity_mps, 1e-6));
  EXPECT_LT(back.attitude.angularDistance(s.attitude), 1e-6);
}

TEST(Setpoints, CommandRoundTripsAndTiltsTheThrustTheSameWay) {
  const ThrottleMap map(settings(0.634, 1.0), 33.55);
  const AttitudeCommand c{0.2, -0.35, 0.4, 30.0};
  const double yaw = 0.7;
  const SetAttitudeTarget m =
      setpoint_from_command(c, yaw, map, AttitudeSetpointStyle::kYawRateOnly);
  EXPECT_EQ(m.type_mask, kIgnoreBodyRollRate | kIgnoreBodyPitchRate);
  EXPECT_NEAR(m.body_yaw_rate, -0.4, 1e-6);  // FRD z is down
  EXPECT_GT(m.thrust, 0.0f);
  EXPECT_LT(m.thrust, 1.0f);
  // The thrust axis (body up in FLU, body -z in FRD) points the same way in the world.
  const Quat q_ned(m.q[0], m.q[1], m.q[2], m.q[3]);
  const Vec3 thrust_enu = quaternion_from_euler({c.roll_rad, c.pitch_rad, yaw}) * Vec3::UnitZ();
  EXPECT_TRUE((q_ned * Vec3(0, 0, -1)).isApprox(ned_from_enu(thrust_enu), 1e-6));
  AttitudeCommand back;
  double yaw_back = 0.0;
  ASSERT_TRUE(command_from_setpoint(m, map, &back, &yaw_back));
  EXPECT_NEAR(back.roll_rad, c.roll_rad, 1e-6);
  EXPECT_NEAR(back.pitch_rad, c.pitch_rad, 1e-6);
  EXPECT_NEAR(back.yaw_rate_radps, c.yaw_rate_radps, 1e-6);
  EXPECT_NEAR(back.thrust_n, c.thrust_n, 1e-4);
  EXPECT_NEAR(yaw_back, yaw, 1e-6);
}

TEST(Setpoints, AnAutopilotRefusesMasksAndNumbersItCannotUse) {
  const ThrottleMap map(settings(0.5, 0.0), 30.0);
  SetAttitudeTarget m = setpoint_from_command(AttitudeCommand{0, 0, 0, 30}, 0.0, map,
                                              AttitudeSetpointStyle::kYawRateOnly);
  AttitudeCommand c;
  double yaw = 0.0;
  m.type_mask |= kIgnoreAttitude;
  EXPECT_FALSE(command_from_setpoint(m, map, &c, &yaw));
  m = setpoint_from_command(AttitudeCommand{0, 0, 0, 30}, 0.0, map,
                            AttitudeSetpointStyle::kYawRateOnly);
  m.thrust = std::nanf("");
  EXPECT_FALSE(command_from_setpoint(m, map, &c, &yaw));
  m = setpoint_from_command(AttitudeCommand{0, 0, 0, 30}, 0.0, map,
                            AttitudeSetpointStyle::kYawRateOnly);
  m.q = {0, 0, 0, 0};
  EXPECT_FALSE(command_from_setpoint(m, map, &c, &yaw));
}

// ArduCopter's handle_message_set_attitude_target (GCS_MAVLink_Copter.cpp) takes all three body
// rates or none and drops anything else; PX4 takes the attitude with any rate mask. The bytes of
// each variant, as the autopilot's decoder sees them.
TEST(Setpoints, EachAutopilotGetsTheBodyRateMaskItAccepts) {
  const ThrottleMap map(settings(0.634, 1.0), 33.55);
  const AttitudeCommand c{0.2, -0.35, 0.4, 30.0};
  EXPECT_EQ(setpoint_style_for(kMavAutopilotArdupilotmega), AttitudeSetpointStyle::kAllBodyRates);
  EXPECT_EQ(setpoint_style_for(kMavAutopilotPx4), AttitudeSetpointStyle::kYawRateOnly);
  EXPECT_EQ(setpoint_style_for(kMavAutopilotGeneric), AttitudeSetpointStyle::kYawRateOnly);
  for (const AttitudeSetpointStyle style :
       {AttitudeSetpointStyle::kAllBodyRates, AttitudeSetpointStyle::kYawRateOnly}) {
    const SetAttitudeTarget m = setpoint_from_command(c, 0.7, map, style);
    std::uint8_t payload[kMaxPayloadLength];
    ASSERT_EQ(encode(m, payload), 51u);
    // Wire order: time_boot_ms, q[4], roll, pitch, yaw rate, thrust, target sys/comp, type_mask.
    float rates[3];
    std::memcpy(rates, payload + 20, sizeof(rates));
    const std::uint8_t mask = payload[38];
    const bool all =
        (mask & (kIgnoreBodyRollRate | kIgnoreBodyPitchRate | kIgnoreBodyYawRate)) == 0;
    const bool none = (mask & (kIgnoreBodyRollRate | kIgnoreBodyPitchRate | kIgnoreBodyYawRate)) ==
                      (kIgnoreBodyRollRate | kIgnoreBodyPitchRate | kIgnoreBodyYawRate);
    EXPECT_EQ(mask & (kIgnoreAttitude | kIgnoreThrottle | kThrustBodySet), 0);
    EXPECT_FLOAT_EQ(rates[2], -0.4f);  // the yaw rate, FRD
    if (style == AttitudeSetpointStyle::kAllBodyRates) {
      EXPECT_EQ(mask, 0);
      EXPECT_TRUE(all || none) << "ArduCopter would drop this message";
      EXPECT_EQ(rates[0], 0.0f);  // roll and pitch rates are used: they must be 0
      EXPECT_EQ(rates[1], 0.0f);
    } else {
      EXPECT_EQ(mask, kIgnoreBodyRollRate | kIgnoreBodyPitchRate);
      EXPECT_FALSE(all || none) << "the yaw rate alone is used";
    }
    // Either way our own decoder (the simulated autopilot's) reads the same command back.
    AttitudeCommand back;
    double yaw_back = 0.0;
    ASSERT_TRUE(command_from_setpoint(m, map, &back, &yaw_back));
    EXPECT_NEAR(back.yaw_rate_radps, 0.4, 1e-6);
    EXPECT_NEAR(back.roll_rad, c.roll_rad, 1e-6);
  }
}

TEST(Setpoints, APositionTargetCarriesTheReferenceInNed) {
  ReferencePoint r;
  r.position_m = Vec3(1.0, 2.0, 3.0);  // ENU
  r.velocity_mps = Vec3(0.5, -0.25, 0.125);
  r.acceleration_mps2 = Vec3(-1.0, 0.5, 2.0);
  r.yaw_rad = 0.3;  // from east, counter-clockwise
  const SetPositionTargetLocalNed m = position_target_from_reference(r);
  EXPECT_FLOAT_EQ(m.x, 2.0f);  // north = ENU y
  EXPECT_FLOAT_EQ(m.y, 1.0f);  // east = ENU x
  EXPECT_FLOAT_EQ(m.z, -3.0f);
  EXPECT_FLOAT_EQ(m.vx, -0.25f);
  EXPECT_FLOAT_EQ(m.vy, 0.5f);
  EXPECT_FLOAT_EQ(m.vz, -0.125f);
  EXPECT_FLOAT_EQ(m.afx, 0.5f);
  EXPECT_FLOAT_EQ(m.afy, -1.0f);
  EXPECT_FLOAT_EQ(m.afz, -2.0f);
  EXPECT_NEAR(m.yaw, kPi / 2 - 0.3, 1e-6);         // from north, clockwise
  EXPECT_EQ(m.type_mask, kPositionIgnoreYawRate);  // position, velocity, acceleration and yaw
  EXPECT_EQ(m.coordinate_frame, kFrameLocalNed);
}

TEST(Setpoints, TheAttitudeTargetReadsBackAsRollAndPitch) {
  const ThrottleMap map(settings(0.634, 1.0), 33.55);
  const SetAttitudeTarget sp = setpoint_from_command(AttitudeCommand{0.2, -0.1, 0.0, 30.0}, 1.1,
                                                     map, AttitudeSetpointStyle::kAllBodyRates);
  AttitudeTarget t;
  t.q = sp.q;
  double roll = 0.0, pitch = 0.0;
  ASSERT_TRUE(attitude_target_roll_pitch(t, &roll, &pitch));
  EXPECT_NEAR(roll, 0.2, 1e-6);
  EXPECT_NEAR(pitch, -0.1, 1e-6);
  t.q = {0, 0, 0, 0};
  EXPECT_FALSE(attitude_target_roll_pitch(t, &roll, &pitch));
}

}  // namespace
}  // namespace mavmpc::mavlink
