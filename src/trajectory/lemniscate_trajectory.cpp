#include "mavmpc/trajectory/lemniscate_trajectory.hpp"

#include <cmath>

#include "mavmpc/core/config_error.hpp"
#include "trajectory/curve_motion.hpp"
#include "trajectory/trajectory_ranges.hpp"

namespace mavmpc {
namespace {

using detail::Jet;

// The unit-size curve (a = 1) as a function of the jet theta, so that x.d, x.dd are time
// derivatives when theta carries time derivatives, and curve derivatives when theta = {th,1,0}.
// Both start (theta = 0) at the crossing point heading into +x, +y.
void unit_curve(LemniscateShape shape, const Jet& theta, Jet& x, Jet& y) {
  if (shape == LemniscateShape::kGerono) {
    const Jet s = detail::sin(theta);
    x = s;
    y = s * detail::cos(theta);
  } else {
    // Bernoulli's crossing point is at pi/2 of its usual parameter; shift so theta = 0 is there
    // and flip the sign of x so it heads into +x like Gerono.
    const Jet u = theta + 0.5 * kPi;
    const Jet su = detail::sin(u);
    const Jet den = su * su + 1.0;
    x = (-1.0 * detail::cos(u)) / den;
    y = (su * detail::cos(u)) / den;
    y = -1.0 * y;
  }
}

}  // namespace

void LemniscateSettings::validate(const std::string& where) const {
  require_each_in_range(where, "center_m", center_m, detail::trajectory_position_range());
  detail::validate_curve_motion(where, "size_m", size_m, speed_mps, ramp_time_s, duration_s);
  require_angle_in_range_deg(where, "yaw_deg", yaw_rad, detail::trajectory_angle_range_deg());
  if (yaw_mode == YawMode::kCenter) {
    throw ConfigError(where + ": 'yaw_mode' = center: must be fixed or tangent");
  }
}

LemniscateTrajectory::LemniscateTrajectory(const LemniscateSettings& settings)
    : settings_(settings) {
  settings_.validate();
  // Lap length by composite Simpson on |p'(theta)| (smooth and periodic, so this converges
  // fast; 4000 intervals give ~1e-12 relative error).
  const int n = 4000;
  const double h = 2.0 * kPi / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    Jet x, y;
    unit_curve(settings_.shape, Jet{i * h, 1.0, 0.0}, x, y);
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    sum += w * std::hypot(x.d, y.d);
  }
  lap_length_m_ = settings_.size_m * sum * h / 3.0;
  theta_rate_radps_ = 2.0 * kPi * settings_.speed_mps / lap_length_m_;
}

double LemniscateTrajectory::lap_period_s() const { return 2.0 * kPi / theta_rate_radps_; }

ReferencePoint LemniscateTrajectory::sample(double t) const {
  const LemniscateSettings& s = settings_;
  const detail::PhaseProfile profile{theta_rate_radps_, s.ramp_time_s, s.duration_s};
  const Jet theta = profile.eval(t);
  Jet x, y;
  unit_curve(s.shape, theta, x, y);

  ReferencePoint p;
  p.time_s = t;
  p.position_m = s.center_m + s.size_m * Vec3(x.v, y.v, 0.0);
  p.velocity_mps = s.size_m * Vec3(x.d, y.d, 0.0);
  p.acceleration_mps2 = s.size_m * Vec3(x.dd, y.dd, 0.0);
  if (s.yaw_mode == YawMode::kTangent) {
    // Geometric tangent, defined even at rest: yaw = atan2(y', x'), and
    // d(yaw)/dt = theta_dot (x' y'' - y' x'') / (x'^2 + y'^2).
    Jet gx, gy;
    unit_curve(s.shape, Jet{theta.v, 1.0, 0.0}, gx, gy);
    p.yaw_rad = wrap_angle(std::atan2(gy.d, gx.d));
    p.yaw_rate_radps = theta.d * (gx.d * gy.dd - gy.d * gx.dd) / (gx.d * gx.d + gy.d * gy.d);
  } else {
    p.yaw_rad = wrap_angle(s.yaw_rad);
  }
  return p;
}

}  // namespace mavmpc
