// Wind: turbulence statistics independent of the step, gust profile, determinism, validation.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/sim/wind.hpp"

namespace mavmpc {
namespace {

struct Stats {
  Vec3 mean = Vec3::Zero();
  Vec3 stddev = Vec3::Zero();
  double lag_correlation = 0.0;  // x axis, at lag = correlation time
};

Stats turbulence_stats(double dt, double duration, double sigma, double tc, std::uint64_t seed) {
  WindSettings s;
  s.turbulence_intensity_mps = sigma;
  s.turbulence_correlation_time_s = tc;
  WindModel wind(s, seed);
  const long n = static_cast<long>(duration / dt);
  const long lag = static_cast<long>(tc / dt + 0.5);
  std::vector<double> x(static_cast<std::size_t>(n));
  Stats st;
  Vec3 sum_sq = Vec3::Zero();
  for (long i = 0; i < n; ++i) {
    const Vec3 v = wind.velocity();
    x[static_cast<std::size_t>(i)] = v.x();
    st.mean += v;
    sum_sq += v.cwiseAbs2();
    wind.advance(dt);
  }
  st.mean /= static_cast<double>(n);
  st.stddev = (sum_sq / static_cast<double>(n) - st.mean.cwiseAbs2()).cwiseSqrt();
  double c = 0.0;
  for (long i = 0; i + lag < n; ++i) {
    c += (x[static_cast<std::size_t>(i)] - st.mean.x()) *
         (x[static_cast<std::size_t>(i + lag)] - st.mean.x());
  }
  st.lag_correlation = c / static_cast<double>(n - lag) / (st.stddev.x() * st.stddev.x());
  return st;
}

TEST(Wind, TurbulenceHasTheConfiguredSigmaAtAnyStep) {
  const double sigma = 1.5, tc = 0.5;
  for (double dt : {0.001, 0.01, 0.05}) {
    const Stats st = turbulence_stats(dt, 4000.0, sigma, tc, 11);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(st.stddev(i), sigma, 0.05 * sigma) << "dt " << dt << " axis " << i;
      EXPECT_NEAR(st.mean(i), 0.0, 0.1 * sigma);
    }
    // Gauss-Markov autocorrelation exp(-lag / T_c) = e^-1 at lag T_c.
    EXPECT_NEAR(st.lag_correlation, std::exp(-1.0), 0.05) << "dt " << dt;
  }
}

TEST(Wind, MeanPlusGustProfilePeaksAtTheConfiguredVelocity) {
  WindSettings s;
  s.mean_mps = Vec3(11.0, 0.0, 0.0);
  s.gusts.push_back({2.0, 1.0, Vec3(0.0, 4.0, -1.0)});
  WindModel wind(s, 1);
  EXPECT_EQ(wind.velocity(), s.mean_mps);  // no turbulence, gust not started
  EXPECT_EQ(wind.gust_velocity(1.999), Vec3::Zero());
  EXPECT_EQ(wind.gust_velocity(3.001), Vec3::Zero());
  EXPECT_NEAR((wind.gust_velocity(2.5) - Vec3(0.0, 4.0, -1.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((wind.gust_velocity(2.25) - Vec3(0.0, 2.0, -0.5)).norm(), 0.0, 1e-12);
  double peak = 0.0;
  for (int i = 0; i < 4000; ++i) {
    wind.advance(0.001);
    peak = std::max(peak, wind.velocity().y());
    EXPECT_DOUBLE_EQ(wind.velocity().x(), 11.0);
  }
  EXPECT_NEAR(peak, 4.0, 1e-9);
  EXPECT_NEAR(wind.time_s(), 4.0, 1e-9);
}

TEST(Wind, DeterministicBySeed) {
  WindSettings s;
  s.turbulence_intensity_mps = 2.0;
  WindModel a(s, 5), b(s, 5), c(s, 6);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    a.advance(0.001);
    b.advance(0.001);
    c.advance(0.001);
    EXPECT_EQ(a.velocity(), b.velocity());
    differs = differs || a.velocity() != c.velocity();
  }
  EXPECT_TRUE(differs);
  a.reset(5);
  WindModel fresh(s, 5);
  EXPECT_EQ(a.velocity(), fresh.velocity());
}

TEST(Wind, ValidationNamesTheField) {
  WindSettings s;
  s.turbulence_intensity_mps = -1.0;
  try {
    s.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("turbulence_intensity_mps"), std::string::npos);
  }
  WindSettings g;
  g.gusts.push_back({0.0, 0.0, Vec3::Zero()});
  try {
    WindModel w(g, 0);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("gusts[0].duration_s"), std::string::npos);
  }
}

}  // namespace
}  // namespace mavmpc
