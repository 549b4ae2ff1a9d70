#pragma once
/// \file The one safety monitor of a flight, in the simulator (`mavmpc run`) and on a vehicle
/// (`mavmpc fly`): it ends the flight when the state leaves the scenario's `safety:` limits, and
/// counts the ticks in which the vehicle sinks below the lowest height the reference has asked
/// for (SafetyLimits, flight/flight_plan.hpp).

#include <optional>
#include <string>

#include "mavmpc/core/types.hpp"
#include "mavmpc/flight/flight_plan.hpp"

namespace mavmpc {

class SafetyMonitor {
 public:
  explicit SafetyMonitor(const SafetyLimits& limits) : limits_(limits) {}

  /// A flight starts with the reference at reference_z_m and the vehicle at vehicle_z_m [m]. The
  /// altitude-loss bound and the sink count start once the vehicle has reached the reference
  /// height (within max_sink_m): a climb from the ground or from below is not a loss.
  void start(double reference_z_m, double vehicle_z_m) noexcept;

  /// Each tick: the reference asked for at this tick (its height joins the lowest so far).
  void note_reference(const ReferencePoint& reference) noexcept;

  /// Checks the state at time_s [s], in this order: finite, tilt (max_tilt_rad), the floor
  /// (min_altitude_m, or an unplanned touchdown on ground at or below it: touchdown_ground_m),
  /// altitude loss (max_altitude_loss_m), and, with check_box, the distance from
  /// reference_position_m (max_position_error_m). Returns why the flight must end, empty while
  /// within the limits; allocates only then.
  std::string check(double time_s, const VehicleState& state, const Vec3& reference_position_m,
                    bool check_box, std::optional<double> touchdown_ground_m = std::nullopt);

  /// Ticks more than max_sink_m below the lowest reference height (once reached), and the
  /// deepest such sink [m] (RunSummary::sink_ticks, max_sink_m).
  int sink_ticks() const { return sink_ticks_; }
  double max_sink_m() const { return max_sink_m_; }

 private:
  SafetyLimits limits_;
  double lowest_reference_z_m_ = 0.0;
  bool reached_reference_height_ = false;
  int sink_ticks_ = 0;
  double max_sink_m_ = 0.0;
};

}  // namespace mavmpc
