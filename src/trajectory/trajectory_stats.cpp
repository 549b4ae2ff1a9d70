#include "mavmpc/trajectory/trajectory_stats.hpp"

#include <cmath>

#include "mavmpc/core/config_error.hpp"

namespace mavmpc {

TrajectoryPeaks trajectory_peaks(const Trajectory& traj, double t_end, double dt_s) {
  require_in_range("trajectory_peaks", "dt_s", dt_s, Range::positive());
  if (!(t_end > 0.0) || !std::isfinite(t_end)) {
    t_end = std::isfinite(traj.duration_s()) ? traj.duration_s() : 0.0;
  }
  TrajectoryPeaks peaks;
  const long steps = static_cast<long>(std::ceil(t_end / dt_s));
  for (long k = 0; k <= steps; ++k) {
    const double t = std::min(static_cast<double>(k) * dt_s, t_end);
    const ReferencePoint p = traj.sample(t);
    const double v = p.velocity_mps.norm();
    const double a = p.acceleration_mps2.norm();
    if (v > peaks.max_speed_mps) {
      peaks.max_speed_mps = v;
      peaks.max_speed_time_s = t;
    }
    if (a > peaks.max_acceleration_mps2) {
      peaks.max_acceleration_mps2 = a;
      peaks.max_acceleration_time_s = t;
    }
    peaks.max_yaw_rate_radps = std::max(peaks.max_yaw_rate_radps, std::abs(p.yaw_rate_radps));
  }
  return peaks;
}

double peak_speed_mps(const Trajectory& traj, double t_end, double dt_s) {
  return trajectory_peaks(traj, t_end, dt_s).max_speed_mps;
}

double peak_acceleration_mps2(const Trajectory& traj, double t_end, double dt_s) {
  return trajectory_peaks(traj, t_end, dt_s).max_acceleration_mps2;
}

}  // namespace mavmpc
