#pragma once
// Private: the ranges the trajectory types check, each written once. Every type checks its
// values in its settings' validate() or its constructor (so C++ users get the checks too); the
// YAML loader reads values only and rethrows the error at the field's line.

#include <string>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/core/types.hpp"

namespace mavmpc::detail {

/// Any point of a trajectory, and a step's amplitude [m].
inline Range trajectory_position_range() { return Range::closed(-1e6, 1e6); }
/// A yaw, a yaw step or a start angle [deg] (ten turns either way).
inline Range trajectory_angle_range_deg() { return Range::closed(-3600.0, 3600.0); }
/// A time from the start of the trajectory, or a length of time [s].
inline Range trajectory_time_range() { return Range::closed(0.0, 1e6); }

/// A periodic curve's size, speed, ramp and duration (circle, lemniscate): size_m in (0, 1e4],
/// speed in (0, 100] m/s, ramp in [0, 1e4] s, duration infinite (run on) or in (0, 1e6] s and
/// at least the ramp up and down.
void validate_curve_motion(const std::string& where, const std::string& size_key, double size_m,
                           double speed_mps, double ramp_time_s, double duration_s);

}  // namespace mavmpc::detail
