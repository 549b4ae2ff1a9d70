#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/flight/metrics.hpp"

namespace mavmpc {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<double> times(double t0, double t1, double dt) {
  std::vector<double> t;
  for (int k = 0; t0 + k * dt <= t1 + 1e-12; ++k) t.push_back(t0 + k * dt);
  return t;
}

TEST(Rmse, ConstantOffset) {
  const auto t = times(0.0, 10.0, 0.01);
  const std::vector<double> ex(t.size(), 0.1), ey(t.size(), -0.2), ez(t.size(), 0.3);
  const RmseResult r = rmse(t, ex, ey, ez, 0.0, 10.0);
  EXPECT_NEAR(r.x, 0.1, 1e-12);
  EXPECT_NEAR(r.y, 0.2, 1e-12);
  EXPECT_NEAR(r.z, 0.3, 1e-12);
  EXPECT_NEAR(r.xyz, std::sqrt(0.14), 1e-12);
  EXPECT_EQ(r.samples, static_cast<int>(t.size()));
  EXPECT_NEAR(max_error_norm(t, ex, ey, ez, 0.0, 10.0), std::sqrt(0.14), 1e-12);
}

TEST(Rmse, SineOverWholePeriodsIsAmplitudeOverSqrt2) {
  // 4 periods of 2 s sampled uniformly (end point excluded): exactly A / sqrt(2).
  std::vector<double> t, ex, ey, ez;
  const int n = 800;
  for (int k = 0; k < n; ++k) {
    t.push_back(8.0 * k / n);
    ex.push_back(0.5 * std::sin(kPi * t.back()));
    ey.push_back(0.0);
    ez.push_back(0.2 * std::cos(kPi * t.back()));
  }
  const RmseResult r = rmse(t, ex, ey, ez, -1.0, 100.0);
  EXPECT_NEAR(r.x, 0.5 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(r.y, 0.0, 1e-15);
  EXPECT_NEAR(r.z, 0.2 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(r.xyz, std::sqrt((0.25 + 0.04) / 2.0), 1e-12);
  EXPECT_NEAR(max_error_norm(t, ex, ey, ez, -1.0, 100.0), 0.5, 1e-6);
}

TEST(Rmse, WindowExcludesOutsideSamples) {
  const std::vector<double> t = {0.0, 1.0, 2.0, 3.0, 4.0};
  const std::vector<double> ex = {100.0, 1.0, -1.0, 1.0, 100.0}, zero(5, 0.0);
  const RmseResult r = rmse(t, ex, zero, zero, 1.0, 3.0);  // inclusive bounds
  EXPECT_EQ(r.samples, 3);
  EXPECT_DOUBLE_EQ(r.x, 1.0);
  EXPECT_DOUBLE_EQ(max_error_norm(t, ex, zero, zero, 1.0, 3.0), 1.0);
  const RmseResult none = rmse(t, ex, zero, zero, 10.0, 20.0);
  EXPECT_EQ(none.samples, 0);
  EXPECT_TRUE(std::isnan(none.xyz));
  EXPECT_TRUE(std::isnan(max_error_norm(t, ex, zero, zero, 10.0, 20.0)));
  EXPECT_THROW(rmse(t, {1.0}, zero, zero, 0.0, 1.0), ConfigError);
}

TEST(RmseTimeWeighted, IsTheRmsOfTheHeldErrorOverTime) {
  // Ticks every 10 ms with one stall of 0.5 s after the third: its large error is held for the
  // whole stall. Independent figure: the zero-order-hold signal resampled on a 1 ms grid, whose
  // per-sample RMS is the RMS over time.
  const std::vector<double> t = {0.0, 0.01, 0.02, 0.52, 0.53};
  const std::vector<double> ex = {0.01, -0.01, 0.10, 0.01, -0.01};
  const std::vector<double> ez = {0.02, 0.02, -0.05, 0.02, 0.02};
  const std::vector<double> zero(t.size(), 0.0);
  std::vector<double> fine_t, fine_x, fine_z;
  for (int ms = 0; ms < 540; ++ms) {
    const double tf = ms * 1e-3;
    std::size_t k = 0;
    while (k + 1 < t.size() && t[k + 1] <= tf + 1e-12) ++k;
    fine_t.push_back(tf);
    fine_x.push_back(ex[k]);
    fine_z.push_back(ez[k]);
  }
  const std::vector<double> fine_zero(fine_t.size(), 0.0);
  const RmseResult held = rmse(fine_t, fine_x, fine_zero, fine_z, -1.0, 1.0);
  const RmseResult w = rmse_time_weighted(t, ex, zero, ez, -1.0, 1.0, 0.01);
  EXPECT_EQ(w.samples, 5);
  EXPECT_NEAR(w.x, held.x, 1e-12);
  EXPECT_NEAR(w.z, held.z, 1e-12);
  EXPECT_NEAR(w.xyz, held.xyz, 1e-12);
  EXPECT_DOUBLE_EQ(w.y, 0.0);
  // The per-tick figure hides the stall: the stalled tick counts one fifth, not 50/54.
  const RmseResult per_tick = rmse(t, ex, zero, ez, -1.0, 1.0);
  EXPECT_LT(per_tick.x, 0.5 * w.x);
}

TEST(RmseTimeWeighted, EqualsThePerSampleRmseOnEvenSamples) {
  std::vector<double> t, ex, ey, ez;
  for (int k = 0; k < 1000; ++k) {
    t.push_back(0.01 * k);
    ex.push_back(0.3 * std::sin(0.7 * k));
    ey.push_back(0.1 * std::cos(1.3 * k));
    ez.push_back(0.05 * (k % 7) - 0.1);
  }
  for (const auto& [t0, t1] : {std::pair{-1.0, 100.0}, std::pair{2.0, 5.5}}) {
    const RmseResult a = rmse(t, ex, ey, ez, t0, t1);
    const RmseResult b = rmse_time_weighted(t, ex, ey, ez, t0, t1, 0.01);
    EXPECT_EQ(a.samples, b.samples);
    EXPECT_NEAR(b.x, a.x, 1e-9 * a.x);
    EXPECT_NEAR(b.y, a.y, 1e-9 * a.y);
    EXPECT_NEAR(b.z, a.z, 1e-9 * a.z);
    EXPECT_NEAR(b.xyz, a.xyz, 1e-9 * a.xyz);
  }
}

TEST(RmseTimeWeighted, EmptyWindowZeroWeightAndSizeMismatch) {
  const std::vector<double> t = {0.0, 1.0, 2.0}, e = {1.0, 2.0, 3.0}, zero(3, 0.0);
  EXPECT_TRUE(std::isnan(rmse_time_weighted(t, e, zero, zero, 5.0, 6.0, 1.0).xyz));
  EXPECT_EQ(rmse_time_weighted(t, e, zero, zero, 5.0, 6.0, 1.0).samples, 0);
  // Only the last sample in the window and no time after it: nothing to weigh.
  const RmseResult last = rmse_time_weighted(t, e, zero, zero, 2.0, 2.0, 0.0);
  EXPECT_EQ(last.samples, 1);
  EXPECT_TRUE(std::isnan(last.x));
  // The window's last sample is weighed by the time to the next sample, inside the window or not.
  EXPECT_DOUBLE_EQ(rmse_time_weighted(t, e, zero, zero, 0.0, 1.0, 0.0).x, std::sqrt(2.5));
  EXPECT_THROW(rmse_time_weighted(t, {1.0}, zero, zero, 0.0, 1.0, 1.0), ConfigError);
}

TEST(StepMetrics, FirstOrderResponse) {
  // y = y0 + (target - y0)(1 - exp(-(t - ts)/tau)) after the step at ts = 1.
  const double tau = 0.4, ts = 1.0, y0 = 2.0, target = 5.0;
  const auto t = times(0.0, 6.0, 1e-4);
  std::vector<double> y;
  for (double tk : t) y.push_back(tk < ts ? y0 : y0 + 3.0 * (1.0 - std::exp(-(tk - ts) / tau)));
  const StepMetrics m = step_metrics(t, y, ts, y0, target);
  EXPECT_TRUE(m.rose);
  EXPECT_TRUE(m.settled);
  EXPECT_NEAR(m.rise_time_s, tau * std::log(9.0), 1e-6);
  EXPECT_DOUBLE_EQ(m.overshoot_pct, 0.0);
  EXPECT_NEAR(m.settling_time_s, tau * std::log(50.0), 1e-6);
}

TEST(StepMetrics, DownwardStepAndFivePercentBand) {
  const double tau = 1.0;
  const auto t = times(0.0, 10.0, 1e-4);
  std::vector<double> y;
  for (double tk : t) y.push_back(-1.0 * (1.0 - std::exp(-tk / tau)));
  const StepMetrics m = step_metrics(t, y, 0.0, 0.0, -1.0, 0.05);
  EXPECT_NEAR(m.rise_time_s, std::log(9.0), 1e-6);
  EXPECT_NEAR(m.settling_time_s, std::log(20.0), 1e-6);
  EXPECT_DOUBLE_EQ(m.overshoot_pct, 0.0);
}

TEST(StepMetrics, SecondOrderUnderdampedOvershoot) {
  for (double zeta : {0.2, 0.5, 0.7}) {
    const double wn = 3.0, wd = wn * std::sqrt(1.0 - zeta * zeta);
    const auto t = times(0.0, 20.0, 1e-4);
    std::vector<double> y;
    for (double tk : t) {
      y.push_back(
          1.0 - std::exp(-zeta * wn * tk) *
                    (std::cos(wd * tk) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(wd * tk)));
    }
    const StepMetrics m = step_metrics(t, y, 0.0, 0.0, 1.0);
    EXPECT_NEAR(m.overshoot_pct, 100.0 * std::exp(-kPi * zeta / std::sqrt(1.0 - zeta * zeta)), 1e-4)
        << "zeta " << zeta;
    EXPECT_TRUE(m.settled);
    // The envelope bound: settled no later than ln(50 / sqrt(1 - zeta^2)) / (zeta wn).
    EXPECT_LE(m.settling_time_s,
              std::log(50.0 / std::sqrt(1.0 - zeta * zeta)) / (zeta * wn) + 1e-3);
    EXPECT_GT(m.rise_time_s, 0.0);
  }
}

TEST(StepMetrics, ResponseThatNeverRisesOrSettles) {
  const auto t = times(0.0, 5.0, 0.01);
  std::vector<double> y;
  for (double tk : t) y.push_back(0.5 * (1.0 - std::exp(-tk)));  // stalls at half the step
  const StepMetrics m = step_metrics(t, y, 0.0, 0.0, 1.0);
  EXPECT_FALSE(m.rose);
  EXPECT_TRUE(std::isnan(m.rise_time_s));
  EXPECT_FALSE(m.settled);
  EXPECT_TRUE(std::isnan(m.settling_time_s));
  EXPECT_DOUBLE_EQ(m.overshoot_pct, 0.0);
  const StepMetrics zero = step_metrics(t, y, 0.0, 1.0, 1.0);
  EXPECT_TRUE(std::isnan(zero.rise_time_s));
  EXPECT_TRUE(std::isnan(zero.overshoot_pct));
  // Already at the target: settled at once.
  const std::vector<double> at(t.size(), 1.0);
  const StepMetrics instant = step_metrics(t, at, 0.0, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(instant.settling_time_s, 0.0);
  EXPECT_DOUBLE_EQ(instant.rise_time_s, 0.0);
}

TEST(Saturation, Fraction) {
  EXPECT_DOUBLE_EQ(saturation_fraction({true, false, false, true}), 0.5);
  EXPECT_DOUBLE_EQ(saturation_fraction({false, false}), 0.0);
  EXPECT_DOUBLE_EQ(saturation_fraction({true}), 1.0);
  EXPECT_TRUE(std::isnan(saturation_fraction({})));
}

TEST(Timing, NearestRankPercentiles) {
  std::vector<double> v;
  for (int k = 100; k >= 1; --k) v.push_back(k);  // unsorted on purpose
  const TimingStats s = timing_stats(v);
  EXPECT_EQ(s.count, 100);
  EXPECT_DOUBLE_EQ(s.mean, 50.5);
  EXPECT_DOUBLE_EQ(s.p50, 50.0);
  EXPECT_DOUBLE_EQ(s.p99, 99.0);
  EXPECT_DOUBLE_EQ(s.max, 100.0);

  const TimingStats odd = timing_stats({5.0, 1.0, 3.0});
  EXPECT_DOUBLE_EQ(odd.p50, 3.0);
  EXPECT_DOUBLE_EQ(odd.p99, 5.0);
  EXPECT_DOUBLE_EQ(odd.mean, 3.0);
  EXPECT_DOUBLE_EQ(timing_stats({4.0, 1.0, 3.0, 2.0}).p50, 2.0);  // lower middle
  const TimingStats one = timing_stats({7.0});
  EXPECT_DOUBLE_EQ(one.p50, 7.0);
  EXPECT_DOUBLE_EQ(one.p99, 7.0);
  EXPECT_TRUE(std::isnan(timing_stats({}).mean));

  const std::vector<double> sorted = {10, 20, 30, 40, 50, 60, 70, 80, 90, 100};
  EXPECT_DOUBLE_EQ(percentile_nearest_rank(sorted, 0.0), 10.0);
  EXPECT_DOUBLE_EQ(percentile_nearest_rank(sorted, 10.0), 10.0);
  EXPECT_DOUBLE_EQ(percentile_nearest_rank(sorted, 11.0), 20.0);
  EXPECT_DOUBLE_EQ(percentile_nearest_rank(sorted, 50.0), 50.0);
  EXPECT_DOUBLE_EQ(percentile_nearest_rank(sorted, 99.0), 100.0);
  EXPECT_DOUBLE_EQ(percentile_nearest_rank(sorted, 100.0), 100.0);
  EXPECT_TRUE(std::isnan(percentile_nearest_rank(sorted, 101.0)));
}

}  // namespace
}  // namespace mavmpc
