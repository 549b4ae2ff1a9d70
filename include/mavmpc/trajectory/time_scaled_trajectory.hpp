#pragma once
/// \file A trajectory flown faster or slower: the same path on a scaled clock.

#include <memory>

#include "mavmpc/trajectory/trajectory.hpp"

namespace mavmpc {

/// The base trajectory on the clock t' = speed t: the same path in 1/speed of the time. By the
/// chain rule the velocity scales with speed, the acceleration with speed^2 (so the peak
/// acceleration of the path is set by speed = sqrt(a_peak / a_peak,base)) and the yaw rate with
/// speed. Used by the aggressiveness sweep of `mavmpc compare` (docs/sweeps.md).
class TimeScaledTrajectory : public Trajectory {
 public:
  /// Throws ConfigError for a null base or a speed that is not finite and > 0.
  TimeScaledTrajectory(std::shared_ptr<const Trajectory> base, double speed);

  ReferencePoint sample(double t) const override;
  /// The base's duration / speed (infinite stays infinite).
  double duration_s() const override;

  double speed() const { return speed_; }

 private:
  std::shared_ptr<const Trajectory> base_;
  double speed_;
};

}  // namespace mavmpc
