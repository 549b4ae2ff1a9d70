#pragma once
/// \file Performance metrics of a closed-loop run: pure functions on sampled signals.
///
/// Signals are std::vector<double> sampled at the times in a matching time vector (seconds,
/// increasing). A size mismatch throws ConfigError (the library's one exception type); everything
/// else is reported in the result (NaN where a quantity is undefined), so metrics never abort a
/// report.

#include <vector>

namespace mavmpc {

/// Root-mean-square error per axis and in total [m].
struct RmseResult {
  double x = 0.0;    ///< sqrt(mean(e_x^2))
  double y = 0.0;    ///< sqrt(mean(e_y^2))
  double z = 0.0;    ///< sqrt(mean(e_z^2))
  double xyz = 0.0;  ///< sqrt(mean(|e|^2)) = sqrt(x^2 + y^2 + z^2)
  int samples = 0;   ///< samples inside the window
};

/// RMSE of the error signals (e.g. position minus reference) over the samples with
/// t_begin <= t <= t_end. Each sample has equal weight (the runner samples at a fixed rate).
/// Total: xyz = sqrt((1/n) sum_k |e_k|^2), the RMS of the error norm. No samples in the window:
/// every field NaN, samples = 0.
RmseResult rmse(const std::vector<double>& time_s, const std::vector<double>& error_x,
                const std::vector<double>& error_y, const std::vector<double>& error_z,
                double t_begin, double t_end);

/// Time-weighted RMSE: each sample's squared error weighted by the time until the next sample
/// (the series' last sample by final_interval_s), over the samples with t_begin <= t <= t_end:
/// xyz = sqrt(sum_k w_k |e_k|^2 / sum_k w_k), per axis alike. Where samples come unevenly (a
/// flight loop that stalled holds its last command, and its error, until the next tick) this is
/// the RMS error over time, which the per-sample rmse() under-weights; for evenly spaced samples
/// with final_interval_s the spacing both are the same. samples = those in the window; every
/// field NaN when there are none or their weights sum to zero. A negative interval (times out of
/// order) weighs zero.
RmseResult rmse_time_weighted(const std::vector<double>& time_s, const std::vector<double>& error_x,
                              const std::vector<double>& error_y,
                              const std::vector<double>& error_z, double t_begin, double t_end,
                              double final_interval_s);

/// max_k |e_k| over the samples with t_begin <= t <= t_end [m]; NaN if there are none.
double max_error_norm(const std::vector<double>& time_s, const std::vector<double>& error_x,
                      const std::vector<double>& error_y, const std::vector<double>& error_z,
                      double t_begin, double t_end);

/// Step-response figures; NaN where undefined (see step_metrics).
struct StepMetrics {
  double rise_time_s = 0.0;      ///< from the 10 % to the 90 % crossing of the step
  double overshoot_pct = 0.0;    ///< peak beyond the target, in % of the step size (>= 0)
  double settling_time_s = 0.0;  ///< from the step time to entering the band for good
  bool rose = false;             ///< the response reached 90 % of the step
  bool settled = false;          ///< the response ended inside the band
};

/// Metrics of a response y(t) to a step from y0 to target applied at step_time_s; only
/// samples with t >= step_time_s count. Crossing times are interpolated linearly between
/// samples. Works for steps in either direction (measured along target - y0).
/// - rise time: time of the first 90 % crossing minus time of the first 10 % crossing; NaN
///   (rose = false) if y never reaches 90 % of the step.
/// - overshoot: 100 max(0, max_t (y - target) / (target - y0)).
/// - settling time: the last time |y - target| leaves band_fraction |target - y0| (2 % band
///   by default), measured from step_time_s; 0 if it never leaves after the step; NaN
///   (settled = false) if the last sample is outside the band.
/// A zero step (target == y0) gives NaN for all three.
StepMetrics step_metrics(const std::vector<double>& time_s, const std::vector<double>& y,
                         double step_time_s, double y0, double target, double band_fraction = 0.02);

/// Tick-to-tick jitter of the attitude commands: what the motors feel as noise on a real vehicle.
struct CommandSmoothness {
  double roll_rad = 0.0;        ///< sqrt(mean((phi_k - phi_k-1)^2)) [rad]
  double pitch_rad = 0.0;       ///< the same of the pitch command [rad]
  double roll_pitch_rad = 0.0;  ///< pooled over both: sqrt((roll^2 + pitch^2) / 2) [rad]
  double thrust_n = 0.0;        ///< sqrt(mean((T_k - T_k-1)^2)) [N]
  int pairs = 0;                ///< consecutive sample pairs used
};

/// RMS change between consecutive command samples over the pairs (k - 1, k) with both times in
/// [t_begin, t_end] (the runner samples once per control tick, so this is per tick). No pair:
/// every figure NaN, pairs = 0.
CommandSmoothness command_smoothness(const std::vector<double>& time_s,
                                     const std::vector<double>& roll_rad,
                                     const std::vector<double>& pitch_rad,
                                     const std::vector<double>& thrust_n, double t_begin,
                                     double t_end);

/// Fraction of ticks whose command was saturated, in [0, 1]; NaN for no ticks.
double saturation_fraction(const std::vector<bool>& saturated);

/// Summary of a set of timings (any unit; the runner uses microseconds).
struct TimingStats {
  double mean = 0.0;
  double p50 = 0.0;  ///< median by nearest rank (the lower middle value for even counts)
  double p99 = 0.0;
  double max = 0.0;
  int count = 0;
};

/// Nearest-rank percentile of sorted values: the value at 1-based rank ceil(p / 100 * n)
/// (rank 1 for p = 0). p in [0, 100]; NaN for no values.
double percentile_nearest_rank(const std::vector<double>& sorted, double p);

/// Mean, nearest-rank p50 and p99, and max; all NaN (count 0) for no samples.
TimingStats timing_stats(std::vector<double> samples);

}  // namespace mavmpc
