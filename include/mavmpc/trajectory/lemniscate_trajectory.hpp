#pragma once
/// \file A horizontal figure-eight (lemniscate of Gerono or of Bernoulli).

#include <limits>

#include "mavmpc/trajectory/circle_trajectory.hpp"

namespace mavmpc {

enum class LemniscateShape {
  /// x = a sin(theta), y = a sin(theta) cos(theta): lobes a wide and a/2 high.
  kGerono,
  /// x = a cos(theta) / (1 + sin^2 theta), y = a sin(theta) cos(theta) / (1 + sin^2 theta).
  kBernoulli,
};

/// Settings of a LemniscateTrajectory. Angles in radians.
struct LemniscateSettings {
  LemniscateShape shape = LemniscateShape::kGerono;
  Vec3 center_m = Vec3(0.0, 0.0, 1.0);  ///< crossing point of the eight; z is the height [m]
  double size_m = 1.0;                  ///< a: half the extent along x, > 0 [m]
  /// Mean speed over one lap (lap length / lap period), > 0 [m/s]. The parameter theta runs
  /// at a constant rate, so the speed along the path varies around this mean.
  double speed_mps = 1.0;
  /// As CircleSettings::ramp_time_s: smooth start from rest (and stop at duration_s) [s].
  double ramp_time_s = 0.0;
  /// Total time, >= 2 ramp_time_s; infinity flies forever [s].
  double duration_s = std::numeric_limits<double>::infinity();
  YawMode yaw_mode = YawMode::kFixed;  ///< kFixed or kTangent
  double yaw_rad = 0.0;                ///< the yaw for YawMode::kFixed [rad]

  /// Throws ConfigError naming the field (by its trajectory-file key), its value and the allowed
  /// range: as CircleSettings::validate() with size_m for the radius.
  void validate(const std::string& where = "lemniscate trajectory") const;
};

/// The figure-eight starts at its crossing point (the centre) heading into the +x, +y lobe.
class LemniscateTrajectory : public Trajectory {
 public:
  /// Validates the settings (throws ConfigError).
  explicit LemniscateTrajectory(const LemniscateSettings& settings);
  ReferencePoint sample(double t) const override;
  double duration_s() const override { return settings_.duration_s; }
  const LemniscateSettings& settings() const { return settings_; }
  /// Length of one lap [m].
  double lap_length_m() const { return lap_length_m_; }
  /// Duration of one lap at cruise rate [s].
  double lap_period_s() const;

 private:
  LemniscateSettings settings_;
  double lap_length_m_ = 0.0;
  double theta_rate_radps_ = 0.0;  // cruise d(theta)/dt
};

}  // namespace mavmpc
