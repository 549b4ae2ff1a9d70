#pragma once
/// \file The trajectory interface: a reference that can be sampled at any time.

#include <limits>

#include "mavmpc/trajectory/reference.hpp"

namespace mavmpc {

/// Which part of a flight a reference is in (MissionTrajectory; every other trajectory is kFlight).
enum class TrajectoryPhase {
  kTakeoff,  ///< climbing from the ground
  kFlight,   ///< the mission
  kLanding,  ///< descending to the ground; the runner's land detector is armed
};

/// A reference trajectory. sample() is const, allocation-free and never throws, so the outer
/// loop may call it every tick. After the end the last position and yaw are held with zero
/// velocity, acceleration and yaw rate.
class Trajectory {
 public:
  virtual ~Trajectory() = default;
  /// The reference at time t [s] (t < 0 gives the start point).
  virtual ReferencePoint sample(double t) const = 0;
  /// Time after which the reference holds still [s]; infinity for endless ones.
  virtual double duration_s() const { return std::numeric_limits<double>::infinity(); }
  /// The flight phase at time t [s].
  virtual TrajectoryPhase phase(double /*t*/) const { return TrajectoryPhase::kFlight; }

  /// Fills out.points[k] = sample(t0 + k out.dt_s) for every point already in out.
  void sample_horizon(double t0, ReferenceHorizon& out) const {
    for (std::size_t k = 0; k < out.points.size(); ++k) {
      out.points[k] = sample(t0 + static_cast<double>(k) * out.dt_s);
    }
  }
};

}  // namespace mavmpc
