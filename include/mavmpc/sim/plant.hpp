#pragma once
/// \file The plant interface: the full simulator and the reduced attitude-loop model (eq. 5)
/// both implement it, so controllers can be tested on either.

#include "mavmpc/core/types.hpp"

namespace mavmpc {

class Plant {
 public:
  virtual ~Plant() = default;
  /// Sets the command held until the next call (roll/pitch [rad], yaw rate [rad/s], thrust [N]).
  virtual void set_command(const AttitudeCommand& command) = 0;
  /// Advances by one fixed integration step.
  virtual void step() = 0;
  /// Fixed integration step [s].
  virtual double step_s() const = 0;
  /// Simulated time [s].
  virtual double time_s() const = 0;
  /// True state at time_s().
  virtual VehicleState state() const = 0;
  /// Restarts at the given state (rotors/attitude loop at hover equilibrium).
  virtual void reset(const VehicleState& initial) = 0;
  /// An additional external force on the body, world frame [N] (tests, fault injection).
  virtual void set_external_force(const Vec3& force_n) = 0;

  /// Steps until time_s() has advanced by duration_s (rounded to whole steps).
  void advance(double duration_s) {
    const long n = static_cast<long>(duration_s / step_s() + 0.5);
    for (long i = 0; i < n; ++i) step();
  }
};

}  // namespace mavmpc
