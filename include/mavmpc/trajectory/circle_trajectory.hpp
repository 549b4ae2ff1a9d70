#pragma once
/// \file A horizontal circle flown at constant speed, with an optional smooth start and stop.

#include <limits>

#include "mavmpc/trajectory/trajectory.hpp"

namespace mavmpc {

/// How a periodic trajectory sets the reference yaw.
enum class YawMode {
  kFixed,    ///< constant yaw_rad
  kTangent,  ///< face the direction of travel
  kCenter,   ///< face the centre (circle only)
};

/// Settings of a CircleTrajectory. Angles in radians.
struct CircleSettings {
  Vec3 center_m = Vec3(0.0, 0.0, 1.0);  ///< centre; its z is the flight height [m]
  double radius_m = 1.0;                ///< > 0 [m]
  double speed_mps = 1.0;               ///< cruise speed along the circle, > 0 [m/s]
  /// Time to ramp the speed from rest to speed_mps (and, with a finite duration, back to
  /// rest at the end) with a quintic smoothstep, so acceleration is continuous; 0 starts
  /// at full speed [s].
  double ramp_time_s = 0.0;
  /// Total time; the reference is at rest again at this time and holds still after it (with
  /// ramp_time_s = 0 it stops abruptly). Infinity (the default) circles forever. Must be
  /// >= 2 ramp_time_s [s].
  double duration_s = std::numeric_limits<double>::infinity();
  double start_angle_rad = 0.0;  ///< polar angle of the start point about the centre [rad]
  bool clockwise = false;        ///< seen from above (z up); default counter-clockwise
  YawMode yaw_mode = YawMode::kFixed;
  double yaw_rad = 0.0;  ///< the yaw for YawMode::kFixed [rad]

  /// Throws ConfigError naming the field (by its trajectory-file key: radius_m, yaw_deg, ...), its
  /// value and the allowed range: centre within 1e6 m, radius in (0, 1e4] m, speed in (0, 100]
  /// m/s, ramp in [0, 1e4] s, duration infinite or in (0, 1e6] s, angles within 3600 deg.
  void validate(const std::string& where = "circle trajectory") const;
};

/// p(t) = c + r [cos phi(t), sin phi(t), 0] with phi = start_angle +/- theta(t), where the
/// angular speed theta_dot rises from 0 to speed / radius over ramp_time_s.
class CircleTrajectory : public Trajectory {
 public:
  /// Validates the settings (throws ConfigError).
  explicit CircleTrajectory(const CircleSettings& settings);
  ReferencePoint sample(double t) const override;
  double duration_s() const override { return settings_.duration_s; }
  const CircleSettings& settings() const { return settings_; }

 private:
  CircleSettings settings_;
};

}  // namespace mavmpc
