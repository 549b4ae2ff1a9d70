#pragma once
/// \file A trajectory moved by a constant offset: `mavmpc fly` flies a scenario relative to where
/// the vehicle is when the flight starts (docs/mavlink.md, "Where the reference is").

#include <memory>

#include "mavmpc/trajectory/trajectory.hpp"

namespace mavmpc {

class ShiftedTrajectory final : public Trajectory {
 public:
  ShiftedTrajectory(std::shared_ptr<const Trajectory> inner, const Vec3& offset_m)
      : inner_(std::move(inner)), offset_m_(offset_m) {}
  ReferencePoint sample(double t) const override {
    ReferencePoint p = inner_->sample(t);
    p.position_m += offset_m_;
    return p;
  }
  double duration_s() const override { return inner_->duration_s(); }
  TrajectoryPhase phase(double t) const override { return inner_->phase(t); }
  const Vec3& offset_m() const { return offset_m_; }

 private:
  std::shared_ptr<const Trajectory> inner_;
  Vec3 offset_m_;
};

}  // namespace mavmpc
