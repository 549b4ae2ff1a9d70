#pragma once
/// \file The rules of the command limits (CommandLimits in model/vehicle_params.hpp), in one place
/// for every controller, safety layer, runner check and test: the safe hover command, "within
/// limits" with one tolerance, clamping, and the tilt compensation of the thrust (eq. 9).

#include "mavmpc/core/types.hpp"
#include "mavmpc/model/vehicle_params.hpp"

namespace mavmpc {

/// Commands within this much of a limit count as inside it. The controllers clamp exactly; the
/// tolerance absorbs rounding only (one rule for the runner, the fault campaign and the tests).
inline constexpr double kCommandLimitTolerance = 1e-9;

/// The safe command: level attitude, no yaw rate, the hover thrust m g clamped into the thrust
/// box. What a controller or safety layer sends when it has nothing to feed back on.
AttitudeCommand hover_command(const VehicleParams& vehicle) noexcept;

/// Whether the command is finite and inside the limits (to kCommandLimitTolerance).
bool within_limits(const AttitudeCommand& c, const CommandLimits& limits) noexcept;

/// Each field of the command clamped into its limit (roll, pitch and yaw rate symmetric, thrust
/// in [thrust_min_n, thrust_max_n]).
AttitudeCommand clamp_to_limits(const AttitudeCommand& c, const CommandLimits& limits) noexcept;

/// eq. (9): the collective thrust [N] whose vertical part is vertical_thrust_n at the given roll
/// and pitch, T = T_z / (cos(phi) cos(theta)), with the angles limited to the command limits so
/// that the division stays well conditioned. Not clamped to the thrust box.
double tilt_compensated_thrust_n(double vertical_thrust_n, double roll_rad, double pitch_rad,
                                 const CommandLimits& limits) noexcept;

}  // namespace mavmpc
