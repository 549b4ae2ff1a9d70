// Odometry sensor: rate, exact latency, noise statistics, bias, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/sim/odometry_sensor.hpp"

namespace mavmpc {
namespace {

// A known trajectory: position, velocity and rates linear in t, attitude rotating about z.
VehicleState truth_at(double t) {
  VehicleState s;
  s.time_s = t;
  s.position_m = Vec3(t, 2.0 * t, -t);
  s.velocity_mps = Vec3(1.0 + t, 0.0, 3.0 * t);
  s.attitude = Quat(Eigen::AngleAxisd(0.5 * t, Vec3::UnitZ()));
  s.body_rate_radps = Vec3(0.1 * t, 0.0, 0.5);
  return s;
}

OdometrySettings noiseless() {
  OdometrySettings s;
  s.position_noise_m = s.velocity_noise_mps = s.attitude_noise_rad = s.body_rate_noise_radps = 0;
  return s;
}

TEST(OdometrySensor, DefaultsResembleMotionCapture) {
  const OdometrySettings s;
  EXPECT_DOUBLE_EQ(s.rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(s.position_noise_m, 0.002);
  EXPECT_DOUBLE_EQ(s.velocity_noise_mps, 0.01);
  EXPECT_NEAR(s.attitude_noise_rad, 0.2 * kPi / 180.0, 1e-15);
  EXPECT_NEAR(s.body_rate_noise_radps, 0.5 * kPi / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(s.latency_s, 0.005);
}

TEST(OdometrySensor, SamplesAtItsRateAndDelaysByExactlyTheLatency) {
  for (double latency : {0.0, 0.005, 0.0123}) {
    OdometrySettings s = noiseless();
    s.latency_s = latency;
    const double dt = 0.001;
    OdometrySensor sensor(s, dt, 1);
    int samples = 0;
    for (int i = 0; i <= 1000; ++i) {
      const double t = i * dt;
      VehicleState m;
      if (!sensor.update(truth_at(t), &m)) continue;
      ++samples;
      EXPECT_EQ(i % 10, 0);  // 100 Hz at a 1 kHz plant
      if (t < latency) continue;
      const VehicleState expected = truth_at(t - latency);
      EXPECT_NEAR(m.time_s, t - latency, 1e-12);
      EXPECT_LT((m.position_m - expected.position_m).norm(), 1e-12) << latency << " " << t;
      EXPECT_LT((m.velocity_mps - expected.velocity_mps).norm(), 1e-12);
      EXPECT_LT((m.body_rate_radps - expected.body_rate_radps).norm(), 1e-12);
      EXPECT_LT(m.attitude.angularDistance(expected.attitude), 1e-9);
    }
    EXPECT_EQ(samples, 101);
  }
}

TEST(OdometrySensor, NoiseHasTheConfiguredSigmaAndBiasTheConfiguredMean) {
  OdometrySettings s;
  s.rate_hz = 1000.0;
  s.position_noise_m = 0.01;
  s.velocity_noise_mps = 0.05;
  s.attitude_noise_rad = 0.02;
  s.body_rate_noise_radps = 0.03;
  s.position_bias_m = Vec3(0.1, -0.2, 0.3);
  s.body_rate_bias_radps = Vec3(0.0, 0.01, 0.0);
  OdometrySensor sensor(s, 0.001, 9);
  const int n = 40000;
  Vec3 sp = Vec3::Zero(), sp2 = Vec3::Zero(), sv2 = Vec3::Zero(), sa2 = Vec3::Zero(),
       sw = Vec3::Zero(), sw2 = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    VehicleState truth;
    truth.time_s = i * 0.001;
    VehicleState m;
    ASSERT_TRUE(sensor.update(truth, &m));
    sp += m.position_m;
    sp2 += m.position_m.cwiseAbs2();
    sv2 += m.velocity_mps.cwiseAbs2();
    const Eigen::AngleAxisd aa(m.attitude);
    const Vec3 rot = aa.angle() * aa.axis();
    sa2 += rot.cwiseAbs2();
    sw += m.body_rate_radps;
    sw2 += m.body_rate_radps.cwiseAbs2();
  }
  const Vec3 mean_p = sp / n;
  const Vec3 std_p = (sp2 / n - mean_p.cwiseAbs2()).cwiseSqrt();
  const Vec3 mean_w = sw / n;
  const Vec3 std_w = (sw2 / n - mean_w.cwiseAbs2()).cwiseSqrt();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(mean_p(i), s.position_bias_m(i), 4.0 * 0.01 / std::sqrt(n));
    EXPECT_NEAR(std_p(i), 0.01, 0.03 * 0.01);
    EXPECT_NEAR(std::sqrt(sv2(i) / n), 0.05, 0.03 * 0.05);
    EXPECT_NEAR(std::sqrt(sa2(i) / n), 0.02, 0.03 * 0.02);
    EXPECT_NEAR(mean_w(i), s.body_rate_bias_radps(i), 4.0 * 0.03 / std::sqrt(n));
    EXPECT_NEAR(std_w(i), 0.03, 0.03 * 0.03);
  }
}

TEST(OdometrySensor, DeterministicBySeed) {
  const OdometrySettings s;
  auto run = [&](std::uint64_t seed) {
    OdometrySensor sensor(s, 0.001, seed);
    std::vector<double> out;
    for (int i = 0; i < 500; ++i) {
      VehicleState m;
      if (sensor.update(truth_at(i * 0.001), &m)) {
        out.insert(out.end(),
                   {m.position_m.x(), m.velocity_mps.y(), m.attitude.z(), m.body_rate_radps.x()});
      }
    }
    return out;
  };
  EXPECT_TRUE(run(4) == run(4));
  EXPECT_FALSE(run(4) == run(5));
}

TEST(OdometrySensor, ValidationNamesTheField) {
  OdometrySettings s;
  s.latency_s = -0.1;
  try {
    OdometrySensor sensor(s, 0.001, 0);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("latency_s"), std::string::npos);
  }
  s = OdometrySettings{};
  s.position_noise_m = -1.0;
  EXPECT_THROW(s.validate(), ConfigError);
}

}  // namespace
}  // namespace mavmpc
