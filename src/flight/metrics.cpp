#include "mavmpc/flight/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "mavmpc/core/config_error.hpp"

namespace mavmpc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void require_same_size(const char* what, std::size_t expected, std::size_t got) {
  if (expected != got) {
    throw ConfigError(std::string(what) + ": signal has " + std::to_string(got) +
                      " samples, time vector has " + std::to_string(expected));
  }
}

// Time at which the segment (t0, v0) -> (t1, v1) reaches level (linear interpolation).
double crossing(double t0, double v0, double t1, double v1, double level) {
  if (v1 == v0) return t1;
  return t0 + (level - v0) / (v1 - v0) * (t1 - t0);
}

// sqrt(sum_k w_k e_k^2 / sum_k w_k) per axis and of the norm, over the samples in
// [t_begin, t_end]; weight(k) >= 0. NaN when no sample is in the window or the weights sum to 0.
template <typename Weight>
RmseResult weighted_rmse(const char* what, const std::vector<double>& time_s,
                         const std::vector<double>& error_x, const std::vector<double>& error_y,
                         const std::vector<double>& error_z, double t_begin, double t_end,
                         Weight&& weight) {
  require_same_size(what, time_s.size(), error_x.size());
  require_same_size(what, time_s.size(), error_y.size());
  require_same_size(what, time_s.size(), error_z.size());
  double sx = 0.0, sy = 0.0, sz = 0.0, total = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < time_s.size(); ++k) {
    if (time_s[k] < t_begin || time_s[k] > t_end) continue;
    const double w = weight(k);
    sx += w * error_x[k] * error_x[k];
    sy += w * error_y[k] * error_y[k];
    sz += w * error_z[k] * error_z[k];
    total += w;
    ++n;
  }
  RmseResult r;
  r.samples = n;
  if (n == 0 || !(total > 0.0)) {
    r.x = r.y = r.z = r.xyz = kNaN;
    return r;
  }
  r.x = std::sqrt(sx / total);
  r.y = std::sqrt(sy / total);
  r.z = std::sqrt(sz / total);
  r.xyz = std::sqrt((sx + sy + sz) / total);
  return r;
}

}  // namespace

RmseResult rmse(const std::vector<double>& time_s, const std::vector<double>& error_x,
                const std::vector<double>& error_y, const std::vector<double>& error_z,
                double t_begin, double t_end) {
  // Weight 1 sums exactly: the same figures as a plain mean of squares.
  return weighted_rmse("rmse", time_s, error_x, error_y, error_z, t_begin, t_end,
                       [](std::size_t) { return 1.0; });
}

RmseResult rmse_time_weighted(const std::vector<double>& time_s, const std::vector<double>& error_x,
                              const std::vector<double>& error_y,
                              const std::vector<double>& error_z, double t_begin, double t_end,
                              double final_interval_s) {
  // The error is held until the next sample (the next tick's command replaces this one).
  return weighted_rmse(
      "rmse_time_weighted", time_s, error_x, error_y, error_z, t_begin, t_end, [&](std::size_t k) {
        const double held_s = k + 1 < time_s.size() ? time_s[k + 1] - time_s[k] : final_interval_s;
        return std::max(0.0, held_s);
      });
}

double max_error_norm(const std::vector<double>& time_s, const std::vector<double>& error_x,
                      const std::vector<double>& error_y, const std::vector<double>& error_z,
                      double t_begin, double t_end) {
  require_same_size("max_error_norm", time_s.size(), error_x.size());
  require_same_size("max_error_norm", time_s.size(), error_y.size());
  require_same_size("max_error_norm", time_s.size(), error_z.size());
  double best = kNaN;
  for (std::size_t k = 0; k < time_s.size(); ++k) {
    if (time_s[k] < t_begin || time_s[k] > t_end) continue;
    const double e =
        std::sqrt(error_x[k] * error_x[k] + error_y[k] * error_y[k] + error_z[k] * error_z[k]);
    if (!(e <= best)) best = e;  // also replaces the initial NaN
  }
  return best;
}

StepMetrics step_metrics(const std::vector<double>& time_s, const std::vector<double>& y,
                         double step_time_s, double y0, double target, double band_fraction) {
  require_same_size("step_metrics", time_s.size(), y.size());
  StepMetrics m;
  m.rise_time_s = m.overshoot_pct = m.settling_time_s = kNaN;
  const double step = target - y0;
  if (!(std::abs(step) > 0.0)) return m;

  // Progress along the step: 0 at y0, 1 at target, for either direction of the step.
  std::vector<double> t, u;
  for (std::size_t k = 0; k < time_s.size(); ++k) {
    if (time_s[k] >= step_time_s) {
      t.push_back(time_s[k]);
      u.push_back((y[k] - y0) / step);
    }
  }
  if (t.empty()) return m;

  // Rise: first crossings of 0.1 and 0.9.
  double t10 = kNaN, t90 = kNaN;
  for (std::size_t k = 0; k < t.size() && std::isnan(t90); ++k) {
    const bool first = k == 0;
    if (std::isnan(t10) && u[k] >= 0.1) {
      t10 = first ? t[k] : crossing(t[k - 1], u[k - 1], t[k], u[k], 0.1);
    }
    if (u[k] >= 0.9) t90 = first ? t[k] : crossing(t[k - 1], u[k - 1], t[k], u[k], 0.9);
  }
  m.rose = !std::isnan(t90);
  if (m.rose) m.rise_time_s = t90 - t10;

  const double peak = *std::max_element(u.begin(), u.end());
  m.overshoot_pct = 100.0 * std::max(0.0, peak - 1.0);

  // Settling: last sample outside the band, then interpolate where it re-enters.
  const double band = band_fraction;
  std::size_t last_out = t.size();
  for (std::size_t k = t.size(); k-- > 0;) {
    if (std::abs(u[k] - 1.0) > band) {
      last_out = k;
      break;
    }
  }
  if (last_out == t.size()) {
    m.settled = true;
    m.settling_time_s = 0.0;
  } else if (last_out + 1 < t.size()) {
    m.settled = true;
    const double e0 = std::abs(u[last_out] - 1.0), e1 = std::abs(u[last_out + 1] - 1.0);
    m.settling_time_s = crossing(t[last_out], e0, t[last_out + 1], e1, band) - step_time_s;
  }
  return m;
}

CommandSmoothness command_smoothness(const std::vector<double>& time_s,
                                     const std::vector<double>& roll_rad,
                                     const std::vector<double>& pitch_rad,
                                     const std::vector<double>& thrust_n, double t_begin,
                                     double t_end) {
  require_same_size("command_smoothness", time_s.size(), roll_rad.size());
  require_same_size("command_smoothness", time_s.size(), pitch_rad.size());
  require_same_size("command_smoothness", time_s.size(), thrust_n.size());
  double sr = 0.0, sp = 0.0, st = 0.0;
  int n = 0;
  for (std::size_t k = 1; k < time_s.size(); ++k) {
    if (time_s[k - 1] < t_begin || time_s[k] > t_end) continue;
    const double dr = roll_rad[k] - roll_rad[k - 1];
    const double dp = pitch_rad[k] - pitch_rad[k - 1];
    const double dt = thrust_n[k] - thrust_n[k - 1];
    sr += dr * dr;
    sp += dp * dp;
    st += dt * dt;
    ++n;
  }
  CommandSmoothness c;
  c.pairs = n;
  if (n == 0) {
    c.roll_rad = c.pitch_rad = c.roll_pitch_rad = c.thrust_n = kNaN;
    return c;
  }
  c.roll_rad = std::sqrt(sr / n);
  c.pitch_rad = std::sqrt(sp / n);
  c.roll_pitch_rad = std::sqrt((sr + sp) / (2.0 * n));
  c.thrust_n = std::sqrt(st / n);
  return c;
}

double saturation_fraction(const std::vector<bool>& saturated) {
  if (saturated.empty()) return kNaN;
  const auto n = std::count(saturated.begin(), saturated.end(), true);
  return static_cast<double>(n) / static_cast<double>(saturated.size());
}

double percentile_nearest_rank(const std::vector<double>& sorted, double p) {
  if (sorted.empty() || !(p >= 0.0 && p <= 100.0)) return kNaN;
  const double n = static_cast<double>(sorted.size());
  // The small tolerance keeps e.g. p = 50, n = 10 at rank 5 despite rounding in p / 100 * n.
  const double rank = std::max(1.0, std::ceil(p / 100.0 * n - 1e-9));
  return sorted[static_cast<std::size_t>(std::min(rank, n)) - 1];
}

TimingStats timing_stats(std::vector<double> samples) {
  TimingStats s;
  s.count = static_cast<int>(samples.size());
  if (samples.empty()) {
    s.mean = s.p50 = s.p99 = s.max = kNaN;
    return s;
  }
  std::sort(samples.begin(), samples.end());
  double sum = 0.0;
  for (double v : samples) sum += v;
  s.mean = sum / static_cast<double>(samples.size());
  s.p50 = percentile_nearest_rank(samples, 50.0);
  s.p99 = percentile_nearest_rank(samples, 99.0);
  s.max = samples.back();
  return s;
}

}  // namespace mavmpc
