#include "mavmpc/trajectory/time_scaled_trajectory.hpp"

#include "mavmpc/core/config_error.hpp"

namespace mavmpc {

TimeScaledTrajectory::TimeScaledTrajectory(std::shared_ptr<const Trajectory> base, double speed)
    : base_(std::move(base)), speed_(speed) {
  if (!base_) throw ConfigError("time-scaled trajectory: no base trajectory");
  // Range::positive() also rejects NaN and infinity.
  require_in_range("time-scaled trajectory", "speed", speed, Range::positive());
}

ReferencePoint TimeScaledTrajectory::sample(double t) const {
  ReferencePoint p = base_->sample(speed_ * t);
  p.time_s = t;
  p.velocity_mps *= speed_;                // d/dt p(s t) = s p'(s t)
  p.acceleration_mps2 *= speed_ * speed_;  // s^2 p''(s t)
  p.yaw_rate_radps *= speed_;
  return p;
}

double TimeScaledTrajectory::duration_s() const { return base_->duration_s() / speed_; }

}  // namespace mavmpc
