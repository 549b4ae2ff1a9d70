#pragma once
/// \file mavmpc's state and command <-> the MAVLink messages that carry them, through the NED
/// conversions of ned_frames.hpp. Nothing else converts frames.

#include <cstdint>

#include "mavmpc/core/types.hpp"
#include "mavmpc/mavlink/messages.hpp"
#include "mavmpc/mavlink/throttle_map.hpp"

namespace mavmpc::mavlink {

/// ODOMETRY (pose in MAV_FRAME_LOCAL_NED or LOCAL_FRD; velocity in MAV_FRAME_BODY_FRD, or in the
/// pose frame for LOCAL_NED/LOCAL_FRD as child frame) -> ENU/FLU state stamped time_s. False
/// for frames it does not know, a non-finite field or a quaternion far from unit norm.
bool state_from_odometry(const Odometry& m, double time_s, VehicleState* state);
/// The ENU/FLU state -> ODOMETRY in LOCAL_NED with body-FRD velocity (as PX4 sends it).
Odometry odometry_from_state(const VehicleState& state, std::uint64_t time_usec);
/// LOCAL_POSITION_NED + ATTITUDE_QUATERNION -> ENU/FLU state stamped time_s (false if not finite).
bool state_from_position_attitude(const LocalPositionNed& p, const AttitudeQuaternion& a,
                                  double time_s, VehicleState* state);

/// The type mask of our set-points: attitude + body yaw rate + throttle; roll and pitch rates
/// ignored.
constexpr std::uint8_t kAttitudeYawRateThrustMask = kIgnoreBodyRollRate | kIgnoreBodyPitchRate;

/// Roll/pitch command at heading yaw_enu_rad (ZYX, ENU/FLU) -> desired R_NED_FRD, the yaw rate
/// as FRD body yaw rate (its z points down: the sign flips), thrust as throttle.
SetAttitudeTarget setpoint_from_command(const AttitudeCommand& command, double yaw_enu_rad,
                                        const ThrottleMap& throttle);
/// The inverse, as an autopilot reads it: roll and pitch of the desired attitude (in mavmpc's
/// ZYX ENU/FLU angles), yaw rate, thrust from throttle. Also returns the set-point's heading.
/// False if a field is not finite or the mask asks for something else than ours.
bool command_from_setpoint(const SetAttitudeTarget& m, const ThrottleMap& throttle,
                           AttitudeCommand* command, double* yaw_enu_rad);

/// The answer to a TIMESYNC request (tc1 = 0): our time now [ns] in tc1, the requester's ts1
/// echoed, addressed back to it.
Timesync timesync_answer(const Timesync& request, std::int64_t now_ns, std::uint8_t to_system,
                         std::uint8_t to_component);

}  // namespace mavmpc::mavlink
