#pragma once
/// \file Where a flight's reference goes on a real vehicle: moved so that it starts where the
/// vehicle is (a mission flown from wherever the vehicle stands, as an autopilot's mission
/// relative to home), or kept where the plan gives it, refused when the vehicle is too far from
/// its start (`mavmpc fly --reference start|absolute`, `--max-start-distance`).

#include <string>

#include "mavmpc/core/types.hpp"
#include "mavmpc/flight/flight_plan.hpp"

namespace mavmpc {

struct ReferencePlacement {
  Vec3 offset_m = Vec3::Zero();  ///< what the reference is moved by [m]
  bool refused = false;          ///< an absolute reference that starts too far away
  std::string text;              ///< the event line, or why it is refused
};

/// vehicle_m: where the vehicle is; reference_start_m: where the plan's reference starts
/// (both in the vehicle's local frame, ENU) [m]. relative_to_start: move the reference there;
/// else refuse when the two are more than max_start_distance_m apart.
ReferencePlacement place_reference(const Vec3& vehicle_m, const Vec3& reference_start_m,
                                   bool relative_to_start, double max_start_distance_m);

/// Moves the plan's reference by offset_m, and its step's set points with it (the step metrics
/// are then taken on the moved reference).
void shift_reference(FlightPlan* plan, const Vec3& offset_m);

}  // namespace mavmpc
