#pragma once
/// \file Dense-sampling summaries of a trajectory (printed by the scenario runner).

#include "mavmpc/trajectory/trajectory.hpp"

namespace mavmpc {

/// Peaks of a trajectory over [0, t_end], found by sampling every dt_s (and at t_end).
struct TrajectoryPeaks {
  double max_speed_mps = 0.0;          ///< max |v|
  double max_speed_time_s = 0.0;       ///< where it occurs
  double max_acceleration_mps2 = 0.0;  ///< max |a| (kinematic, gravity not included)
  double max_acceleration_time_s = 0.0;
  double max_yaw_rate_radps = 0.0;  ///< max |yaw_rate|
};

/// Samples traj on [0, t_end] every dt_s. For endless trajectories (duration_s() infinite)
/// pass the time of interest as t_end; t_end <= 0 or non-finite falls back to duration_s() if
/// finite, else 0. Requires dt_s > 0 (throws ConfigError otherwise).
TrajectoryPeaks trajectory_peaks(const Trajectory& traj, double t_end, double dt_s = 1e-3);
/// max |v| over [0, t_end] sampled every dt_s [m/s].
double peak_speed_mps(const Trajectory& traj, double t_end, double dt_s = 1e-3);
/// max |a| over [0, t_end] sampled every dt_s [m/s^2].
double peak_acceleration_mps2(const Trajectory& traj, double t_end, double dt_s = 1e-3);

}  // namespace mavmpc
