#pragma once
/// \file The MAVLink messages mavmpc speaks, as plain structs with their wire encoding.
///
/// Every id, CRC_EXTRA, length and field offset below comes from MAVLink's message definitions
/// (message_definitions/v1.0/common.xml and minimal.xml of mavlink/mavlink): base fields are
/// sent sorted by type size (largest first, stable), extension fields follow in declaration
/// order, and CRC_EXTRA is the MCRF4XX checksum of "NAME type name ..." over the base fields,
/// folded to 8 bits. tests/mavlink/ checks the encoding against node-mavlink, an independent
/// implementation. Fields are little-endian on the wire; units and frames are MAVLink's (NED/FRD,
/// see ned_frames.hpp), not mavmpc's.

#include <array>
#include <cstddef>
#include <cstdint>

#include "mavmpc/mavlink/codec.hpp"

namespace mavmpc::mavlink {

// Message ids (common.xml / minimal.xml).
constexpr std::uint32_t kIdHeartbeat = 0;
constexpr std::uint32_t kIdParamRequestRead = 20;
constexpr std::uint32_t kIdParamValue = 22;
constexpr std::uint32_t kIdAttitudeQuaternion = 31;
constexpr std::uint32_t kIdLocalPositionNed = 32;
constexpr std::uint32_t kIdCommandLong = 76;
constexpr std::uint32_t kIdCommandAck = 77;
constexpr std::uint32_t kIdSetAttitudeTarget = 82;
constexpr std::uint32_t kIdAttitudeTarget = 83;
constexpr std::uint32_t kIdSetPositionTargetLocalNed = 84;
constexpr std::uint32_t kIdTimesync = 111;
constexpr std::uint32_t kIdStatustext = 253;
constexpr std::uint32_t kIdExtendedSysState = 245;
constexpr std::uint32_t kIdOdometry = 331;

/// id, CRC_EXTRA, base length, length with extensions (computed from common.xml, see above).
inline constexpr MessageInfo kKnownMessages[] = {
    {kIdHeartbeat, 50, 9, 9, "HEARTBEAT"},
    {kIdParamRequestRead, 214, 20, 20, "PARAM_REQUEST_READ"},
    {kIdParamValue, 220, 25, 25, "PARAM_VALUE"},
    {kIdAttitudeQuaternion, 246, 32, 48, "ATTITUDE_QUATERNION"},
    {kIdLocalPositionNed, 185, 28, 28, "LOCAL_POSITION_NED"},
    {kIdCommandLong, 152, 33, 33, "COMMAND_LONG"},
    {kIdCommandAck, 143, 3, 10, "COMMAND_ACK"},
    {kIdSetAttitudeTarget, 49, 39, 51, "SET_ATTITUDE_TARGET"},
    {kIdAttitudeTarget, 22, 37, 37, "ATTITUDE_TARGET"},
    {kIdSetPositionTargetLocalNed, 143, 53, 53, "SET_POSITION_TARGET_LOCAL_NED"},
    {kIdTimesync, 34, 16, 18, "TIMESYNC"},
    {kIdStatustext, 83, 51, 54, "STATUSTEXT"},
    {kIdExtendedSysState, 130, 2, 2, "EXTENDED_SYS_STATE"},
    {kIdOdometry, 91, 230, 233, "ODOMETRY"},
};

// Enum values used (common.xml / minimal.xml).
constexpr std::uint8_t kMavTypeQuadrotor = 2;
constexpr std::uint8_t kMavTypeHexarotor = 13;
constexpr std::uint8_t kMavTypeOnboardController = 18;
constexpr std::uint8_t kMavAutopilotGeneric = 0;
constexpr std::uint8_t kMavAutopilotArdupilotmega = 3;
constexpr std::uint8_t kMavAutopilotInvalid = 8;
constexpr std::uint8_t kMavAutopilotPx4 = 12;
constexpr std::uint8_t kMavModeFlagCustomModeEnabled = 1;
constexpr std::uint8_t kMavModeFlagSafetyArmed = 128;
constexpr std::uint8_t kMavStateStandby = 3;
constexpr std::uint8_t kMavStateActive = 4;
constexpr std::uint8_t kMavlinkVersion = 3;
constexpr std::uint8_t kCompIdAutopilot1 = 1;
constexpr std::uint8_t kCompIdOnboardComputer = 191;
constexpr std::uint16_t kCmdNavTakeoff = 22;
constexpr std::uint16_t kCmdDoSetMode = 176;
constexpr std::uint16_t kCmdComponentArmDisarm = 400;
constexpr std::uint16_t kCmdSetMessageInterval = 511;
constexpr std::uint8_t kResultAccepted = 0;
constexpr std::uint8_t kResultTemporarilyRejected = 1;
constexpr std::uint8_t kResultDenied = 2;
constexpr std::uint8_t kResultUnsupported = 3;
constexpr std::uint8_t kResultFailed = 4;
constexpr std::uint8_t kFrameLocalNed = 1;
/// MAV_LANDED_STATE (EXTENDED_SYS_STATE.landed_state).
constexpr std::uint8_t kLandedStateUndefined = 0;
constexpr std::uint8_t kLandedStateOnGround = 1;
constexpr std::uint8_t kLandedStateInAir = 2;
/// MAV_PARAM_TYPE: PX4 sends integer parameters bytewise in PARAM_VALUE's float.
constexpr std::uint8_t kParamTypeInt32 = 6;
/// POSITION_TARGET_TYPEMASK: ignore the force flag, yaw and yaw rate (bits 9, 10, 11).
constexpr std::uint16_t kPositionIgnoreYaw = 1024;
constexpr std::uint16_t kPositionIgnoreYawRate = 2048;
constexpr std::uint8_t kFrameBodyFrd = 12;
constexpr std::uint8_t kFrameLocalFrd = 20;
/// ATTITUDE_TARGET_TYPEMASK bits.
constexpr std::uint8_t kIgnoreBodyRollRate = 1;
constexpr std::uint8_t kIgnoreBodyPitchRate = 2;
constexpr std::uint8_t kIgnoreBodyYawRate = 4;
constexpr std::uint8_t kThrustBodySet = 32;
constexpr std::uint8_t kIgnoreThrottle = 64;
constexpr std::uint8_t kIgnoreAttitude = 128;
/// PX4 custom mode: the main mode sits in bits 16..23 (px4_custom_mode.h); OFFBOARD is 6,
/// POSCTL 3. ArduCopter's GUIDED_NOGPS is custom mode 20.
constexpr std::uint32_t kPx4MainModeShift = 16;
constexpr std::uint32_t kPx4MainModePosctl = 3;
constexpr std::uint32_t kPx4MainModeOffboard = 6;
constexpr std::uint32_t kArduCopterGuided = 4;
constexpr std::uint32_t kArduCopterLand = 9;
constexpr std::uint32_t kArduCopterGuidedNoGps = 20;

struct Heartbeat {
  std::uint32_t custom_mode = 0;
  std::uint8_t type = 0;
  std::uint8_t autopilot = 0;
  std::uint8_t base_mode = 0;
  std::uint8_t system_status = 0;
  std::uint8_t mavlink_version = kMavlinkVersion;
};

struct AttitudeQuaternion {
  std::uint32_t time_boot_ms = 0;
  float q1 = 1, q2 = 0, q3 = 0, q4 = 0;               ///< w, x, y, z of R_NED_FRD
  float rollspeed = 0, pitchspeed = 0, yawspeed = 0;  ///< FRD body rates [rad/s]
  std::array<float, 4> repr_offset_q{};               ///< extension
};

struct LocalPositionNed {
  std::uint32_t time_boot_ms = 0;
  float x = 0, y = 0, z = 0;     ///< NED [m]
  float vx = 0, vy = 0, vz = 0;  ///< NED [m/s]
};

struct CommandLong {
  std::array<float, 7> param{};
  std::uint16_t command = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint8_t confirmation = 0;
};

struct CommandAck {
  std::uint16_t command = 0;
  std::uint8_t result = 0;
  std::uint8_t progress = 0;          ///< extension
  std::int32_t result_param2 = 0;     ///< extension
  std::uint8_t target_system = 0;     ///< extension
  std::uint8_t target_component = 0;  ///< extension
};

struct SetAttitudeTarget {
  std::uint32_t time_boot_ms = 0;
  std::array<float, 4> q{1, 0, 0, 0};  ///< w, x, y, z of R_NED_FRD (desired)
  float body_roll_rate = 0, body_pitch_rate = 0, body_yaw_rate = 0;  ///< FRD [rad/s]
  float thrust = 0;  ///< normalised collective throttle in [0, 1]
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint8_t type_mask = 0;
  std::array<float, 3> thrust_body{};  ///< extension
};

/// The attitude target the vehicle's attitude controller tracks (what it made of ours).
struct AttitudeTarget {
  std::uint32_t time_boot_ms = 0;
  std::array<float, 4> q{1, 0, 0, 0};                                ///< w, x, y, z of R_NED_FRD
  float body_roll_rate = 0, body_pitch_rate = 0, body_yaw_rate = 0;  ///< FRD [rad/s]
  float thrust = 0;  ///< the collective throttle it uses, [0, 1]
  std::uint8_t type_mask = 0;
};

/// A position set-point for the autopilot's own position controller (LOCAL_NED).
struct SetPositionTargetLocalNed {
  std::uint32_t time_boot_ms = 0;
  float x = 0, y = 0, z = 0;        ///< NED [m]
  float vx = 0, vy = 0, vz = 0;     ///< NED [m/s]
  float afx = 0, afy = 0, afz = 0;  ///< NED [m/s^2]
  float yaw = 0, yaw_rate = 0;      ///< [rad], [rad/s] about NED down
  std::uint16_t type_mask = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint8_t coordinate_frame = kFrameLocalNed;
};

struct ParamRequestRead {
  std::int16_t param_index = -1;  ///< -1: by param_id
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::array<char, 16> param_id{};  ///< not NUL-terminated when 16 characters long
};

struct ParamValue {
  float param_value = 0;
  std::uint16_t param_count = 0;
  std::uint16_t param_index = 0;
  std::array<char, 16> param_id{};
  std::uint8_t param_type = 0;
};

struct ExtendedSysState {
  std::uint8_t vtol_state = 0;
  std::uint8_t landed_state = kLandedStateUndefined;
};

struct Timesync {
  std::int64_t tc1 = 0;               ///< responder's time [ns]; 0 in a request
  std::int64_t ts1 = 0;               ///< requester's time [ns]
  std::uint8_t target_system = 0;     ///< extension
  std::uint8_t target_component = 0;  ///< extension
};

struct Statustext {
  std::uint8_t severity = 6;    ///< MAV_SEVERITY (6 = info)
  std::array<char, 50> text{};  ///< not NUL-terminated when 50 characters long
  std::uint16_t id = 0;         ///< extension
  std::uint8_t chunk_seq = 0;   ///< extension
};

struct Odometry {
  std::uint64_t time_usec = 0;
  float x = 0, y = 0, z = 0;                          ///< position in frame_id [m]
  std::array<float, 4> q{1, 0, 0, 0};                 ///< w, x, y, z: attitude in frame_id
  float vx = 0, vy = 0, vz = 0;                       ///< velocity in child_frame_id [m/s]
  float rollspeed = 0, pitchspeed = 0, yawspeed = 0;  ///< body rates [rad/s]
  std::array<float, 21> pose_covariance{};
  std::array<float, 21> velocity_covariance{};
  std::uint8_t frame_id = kFrameLocalNed;
  std::uint8_t child_frame_id = kFrameBodyFrd;
  std::uint8_t reset_counter = 0;   ///< extension
  std::uint8_t estimator_type = 0;  ///< extension
  std::int8_t quality = 0;          ///< extension
};

/// Each encode writes the full payload (max_length bytes) into out (at least 255 bytes) and
/// returns its length; encode_frame() truncates it. Each decode reads a zero-extended payload
/// (Frame::payload) and never fails.
std::size_t encode(const Heartbeat& m, std::uint8_t* out);
std::size_t encode(const AttitudeQuaternion& m, std::uint8_t* out);
std::size_t encode(const LocalPositionNed& m, std::uint8_t* out);
std::size_t encode(const CommandLong& m, std::uint8_t* out);
std::size_t encode(const CommandAck& m, std::uint8_t* out);
std::size_t encode(const SetAttitudeTarget& m, std::uint8_t* out);
std::size_t encode(const Timesync& m, std::uint8_t* out);
std::size_t encode(const Statustext& m, std::uint8_t* out);
std::size_t encode(const Odometry& m, std::uint8_t* out);
std::size_t encode(const AttitudeTarget& m, std::uint8_t* out);
std::size_t encode(const SetPositionTargetLocalNed& m, std::uint8_t* out);
std::size_t encode(const ParamRequestRead& m, std::uint8_t* out);
std::size_t encode(const ParamValue& m, std::uint8_t* out);
std::size_t encode(const ExtendedSysState& m, std::uint8_t* out);

void decode(const Frame& f, Heartbeat* m);
void decode(const Frame& f, AttitudeQuaternion* m);
void decode(const Frame& f, LocalPositionNed* m);
void decode(const Frame& f, CommandLong* m);
void decode(const Frame& f, CommandAck* m);
void decode(const Frame& f, SetAttitudeTarget* m);
void decode(const Frame& f, Timesync* m);
void decode(const Frame& f, Statustext* m);
void decode(const Frame& f, Odometry* m);
void decode(const Frame& f, AttitudeTarget* m);
void decode(const Frame& f, SetPositionTargetLocalNed* m);
void decode(const Frame& f, ParamRequestRead* m);
void decode(const Frame& f, ParamValue* m);
void decode(const Frame& f, ExtendedSysState* m);

/// The message id of each struct (for a generic send()).
constexpr std::uint32_t message_id(const Heartbeat&) { return kIdHeartbeat; }
constexpr std::uint32_t message_id(const AttitudeQuaternion&) { return kIdAttitudeQuaternion; }
constexpr std::uint32_t message_id(const LocalPositionNed&) { return kIdLocalPositionNed; }
constexpr std::uint32_t message_id(const CommandLong&) { return kIdCommandLong; }
constexpr std::uint32_t message_id(const CommandAck&) { return kIdCommandAck; }
constexpr std::uint32_t message_id(const SetAttitudeTarget&) { return kIdSetAttitudeTarget; }
constexpr std::uint32_t message_id(const Timesync&) { return kIdTimesync; }
constexpr std::uint32_t message_id(const Statustext&) { return kIdStatustext; }
constexpr std::uint32_t message_id(const Odometry&) { return kIdOdometry; }
constexpr std::uint32_t message_id(const AttitudeTarget&) { return kIdAttitudeTarget; }
constexpr std::uint32_t message_id(const SetPositionTargetLocalNed&) {
  return kIdSetPositionTargetLocalNed;
}
constexpr std::uint32_t message_id(const ParamRequestRead&) { return kIdParamRequestRead; }
constexpr std::uint32_t message_id(const ParamValue&) { return kIdParamValue; }
constexpr std::uint32_t message_id(const ExtendedSysState&) { return kIdExtendedSysState; }

}  // namespace mavmpc::mavlink
