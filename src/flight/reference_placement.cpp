#include "mavmpc/flight/reference_placement.hpp"

#include <memory>

#include "core/text_format.hpp"
#include "mavmpc/trajectory/shifted_trajectory.hpp"

namespace mavmpc {

ReferencePlacement place_reference(const Vec3& vehicle_m, const Vec3& reference_start_m,
                                   bool relative_to_start, double max_start_distance_m) {
  ReferencePlacement p;
  if (relative_to_start) {
    p.offset_m = vehicle_m - reference_start_m;
    p.text =
        detail::format_text("reference starts where the vehicle is: moved by (%.2f, %.2f, %.2f) m",
                            p.offset_m.x(), p.offset_m.y(), p.offset_m.z());
    return p;
  }
  const double distance_m = (vehicle_m - reference_start_m).norm();
  if (distance_m > max_start_distance_m) {
    p.refused = true;
    p.text = detail::format_text(
        "the vehicle is %.2f m from the reference's start (%.2f, %.2f, %.2f) m (at %.2f, %.2f, "
        "%.2f) m, more than --max-start-distance %.2f m: fly with --reference start, or move "
        "the vehicle",
        distance_m, reference_start_m.x(), reference_start_m.y(), reference_start_m.z(),
        vehicle_m.x(), vehicle_m.y(), vehicle_m.z(), max_start_distance_m);
  }
  return p;
}

void shift_reference(FlightPlan* plan, const Vec3& offset_m) {
  plan->trajectory = std::make_shared<ShiftedTrajectory>(plan->trajectory, offset_m);
  if (plan->step) {
    plan->step->from_m += offset_m(plan->step->axis);
    plan->step->to_m += offset_m(plan->step->axis);
  }
}

}  // namespace mavmpc
