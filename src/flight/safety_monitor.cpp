#include "mavmpc/flight/safety_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/text_format.hpp"
#include "mavmpc/core/config_error.hpp"

namespace mavmpc {
namespace {

// The value that crossed a bound, with as many significant digits as it takes to tell it from
// the bound (a 0.4 mm dip below 0 prints as -0.0004, not -0.00).
std::string crossing_text(double value, double bound) {
  for (int digits = 3; digits < 17; ++digits) {
    const std::string v = detail::format_text("%.*g", digits, value);
    if (std::strtod(v.c_str(), nullptr) != bound) {
      const std::string b = detail::format_text("%.*g", digits, bound);
      if (v != b) return v;
    }
  }
  return detail::format_text("%.17g", value);
}

}  // namespace

void SafetyMonitor::start(double reference_z_m, double vehicle_z_m) noexcept {
  lowest_reference_z_m_ = reference_z_m;
  reached_reference_height_ = vehicle_z_m >= reference_z_m - limits_.max_sink_m;
  sink_ticks_ = 0;
  max_sink_m_ = 0.0;
}

void SafetyMonitor::note_reference(const ReferencePoint& reference) noexcept {
  lowest_reference_z_m_ = std::min(lowest_reference_z_m_, reference.position_m.z());
}

std::string SafetyMonitor::check(double time_s, const VehicleState& state,
                                 const Vec3& reference_position_m, bool check_box,
                                 std::optional<double> touchdown_ground_m) {
  const double sink_m = lowest_reference_z_m_ - state.position_m.z();
  reached_reference_height_ = reached_reference_height_ || sink_m <= limits_.max_sink_m;
  if (reached_reference_height_ && sink_m > limits_.max_sink_m) {
    ++sink_ticks_;
    max_sink_m_ = std::max(max_sink_m_, sink_m);
  }
  const std::optional<double>& floor_m = limits_.min_altitude_m;
  const bool hit_floor = touchdown_ground_m && floor_m && *touchdown_ground_m <= *floor_m;
  if (!is_finite(state)) {
    return detail::format_text("non-finite vehicle state at t = %.2f s", time_s);
  }
  if (tilt_rad(state) > limits_.max_tilt_rad) {
    return detail::format_text("flipped: tilt %.1f deg (limit %.1f deg) at t = %.2f s",
                               tilt_rad(state) * 180.0 / kPi, limits_.max_tilt_rad * 180.0 / kPi,
                               time_s);
  }
  if (hit_floor || (floor_m && state.position_m.z() < *floor_m)) {
    return "hit the ground (z = " + crossing_text(state.position_m.z(), *floor_m) +
           " m, below safety.min_altitude_m = " + format_number(*floor_m) +
           " m) at t = " + detail::format_text("%.2f", time_s) + " s";
  }
  if (reached_reference_height_ && sink_m > limits_.max_altitude_loss_m) {
    return detail::format_text(
        "lost altitude: z = %.3f m is %.3f m below the lowest reference height %.3f m (limit "
        "safety.max_altitude_loss_m = %s m) at t = %.2f s: the vehicle cannot hold its height",
        state.position_m.z(), sink_m, lowest_reference_z_m_,
        format_number(limits_.max_altitude_loss_m).c_str(), time_s);
  }
  if (check_box) {
    const double err = (state.position_m - reference_position_m).norm();
    if (err > limits_.max_position_error_m) {
      return "left the safety box: " + crossing_text(err, limits_.max_position_error_m) +
             " m from the reference (limit safety.max_position_error_m = " +
             format_number(limits_.max_position_error_m) +
             " m) at t = " + detail::format_text("%.2f", time_s) + " s";
    }
  }
  return {};
}

}  // namespace mavmpc
