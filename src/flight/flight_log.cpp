#include "mavmpc/flight/flight_log.hpp"

#include <algorithm>
#include <cmath>

#include "mavmpc/trajectory/trajectory_stats.hpp"

namespace mavmpc {

RunSummary summarize_flight(const FlightPlan& plan, const std::vector<TickRecord>& ticks,
                            std::optional<double> ground_height_m) {
  RunSummary s;
  const std::size_t n = ticks.size();
  std::vector<double> t(n), ex(n), ey(n), ez(n), solve(n), roll(n), pitch(n), thrust(n);
  std::vector<bool> sat(n);
  // A landing's reference aims below the ground to press the vehicle onto it: the vehicle can be
  // no lower than the ground, so the error is measured from the reference clipped there.
  for (std::size_t i = 0; i < n; ++i) {
    const TickRecord& r = ticks[i];
    t[i] = r.time_s;
    Vec3 reachable = r.reference.position_m;
    if (ground_height_m) reachable.z() = std::max(reachable.z(), *ground_height_m);
    const Vec3 e = r.truth.position_m - reachable;
    ex[i] = e.x();
    ey[i] = e.y();
    ez[i] = e.z();
    solve[i] = r.info.solve_time_us;
    roll[i] = r.command.roll_rad;
    pitch[i] = r.command.pitch_rad;
    thrust[i] = r.command.thrust_n;
    sat[i] = r.saturated;
    if (r.status == ControllerStatus::kSolverFailed) ++s.solver_failures;
    if (r.status == ControllerStatus::kInvalidInput) ++s.invalid_inputs;
    if (r.status == ControllerStatus::kStaleState) ++s.stale_state_ticks;
    if (r.status == ControllerStatus::kDeadline) ++s.deadline_misses;
    if (r.status == ControllerStatus::kIterationLimit) ++s.iteration_limits;
    if (r.status == ControllerStatus::kReferenceLimited) ++s.reference_limited_ticks;
    if (r.odometry_rejected) ++s.odometry_rejected;
    if (r.odometry_outlier) ++s.odometry_outliers;
  }
  double t_end = n > 0 ? t.back() : 0.0;
  // After a landing the vehicle sits on the ground under a reference that aims below it: the
  // tracking figures cover the flight up to the landing.
  for (std::size_t i = 0; i < n; ++i) {
    if (ticks[i].landed) {
      t_end = i > 0 ? t[i - 1] : t[0];
      break;
    }
  }
  s.rmse = rmse(t, ex, ey, ez, plan.metrics_start_s, t_end);
  s.rmse_time_weighted =
      rmse_time_weighted(t, ex, ey, ez, plan.metrics_start_s, t_end, 1.0 / plan.control_rate_hz);
  s.max_error_m = max_error_norm(t, ex, ey, ez, plan.metrics_start_s, t_end);
  const std::vector<double> zero(n, 0.0);
  s.max_altitude_error_m = max_error_norm(t, zero, zero, ez, plan.metrics_start_s, t_end);
  if (plan.step && n > 0) {
    std::vector<double> y(n);
    for (std::size_t i = 0; i < n; ++i) y[i] = ticks[i].truth.position_m(plan.step->axis);
    s.step = step_metrics(t, y, plan.step->step_time_s, plan.step->from_m, plan.step->to_m);
  }
  s.solve_time_us = timing_stats(solve);
  s.command_smoothness = command_smoothness(t, roll, pitch, thrust, plan.metrics_start_s, t_end);
  for (std::size_t i = 0; i < n; ++i) {
    if (t[i] >= plan.metrics_start_s) {
      s.max_tilt_rad = std::max(s.max_tilt_rad, tilt_rad(ticks[i].truth));
    }
  }
  if (plan.observer_enabled) {
    std::vector<double> fx(n), fy(n), fz(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 e = ticks[i].external_force_est_n - ticks[i].external_force_true_n;
      fx[i] = e.x();
      fy[i] = e.y();
      fz[i] = e.z();
    }
    s.force_error_n = rmse(t, fx, fy, fz, plan.metrics_start_s, t_end);
  } else {
    const double nan = std::nan("");
    s.force_error_n = RmseResult{nan, nan, nan, nan, 0};
  }
  s.saturation_fraction = n > 0 ? saturation_fraction(sat) : 0.0;
  s.duration_s = n > 0 ? t.back() + 1.0 / plan.control_rate_hz : 0.0;
  const TrajectoryPeaks peaks = trajectory_peaks(*plan.trajectory, plan.duration_s);
  s.reference_peak_speed_mps = peaks.max_speed_mps;
  s.reference_peak_acceleration_mps2 = peaks.max_acceleration_mps2;
  return s;
}

}  // namespace mavmpc
