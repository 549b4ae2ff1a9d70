// The observer's velocity-bias state (estimate_velocity_bias): odometry whose velocity disagrees
// with its own position (v_meas = v + b_v, as ArduPilot's EKF gives) is explained as a bias, not
// as a force; without the state the same data give a spurious F_ext, the cause of the MPCs'
// steady hover offset (tests/estimation/test_offset_free_hover.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/estimation/disturbance_observer.hpp"
#include "support/allocation_counter.hpp"

namespace mavmpc {
namespace {

// A vehicle at rest at hover thrust whose odometry carries a velocity bias: position and
// attitude true plus noise, velocity = bias plus noise (the simulated sensor's defaults).
class BiasedRestOdometry {
 public:
  BiasedRestOdometry(const Vec3& bias_mps, std::uint64_t seed) : bias_(bias_mps), rng_(seed) {}
  VehicleState at(double t) {
    VehicleState s;
    s.time_s = t;
    s.position_m = Vec3(0.0, 0.0, 1.0) + 0.002 * gauss();
    s.velocity_mps = bias_ + 0.01 * gauss();
    return s;
  }

 private:
  Vec3 gauss() {
    const double a = n_(rng_), b = n_(rng_), c = n_(rng_);
    return Vec3(a, b, c);
  }
  Vec3 bias_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> n_;
};

// Feeds 100 Hz biased odometry of a vehicle at rest for duration_s.
DisturbanceObserver observe_biased_rest(const DisturbanceObserverSettings& s, const Vec3& bias,
                                        double duration_s) {
  const VehicleParams v = neo_hexacopter();
  DisturbanceObserver obs(v, s);
  obs.set_command(AttitudeCommand{0, 0, 0, v.hover_thrust_n()});
  BiasedRestOdometry odometry(bias, 11);
  for (int k = 0; k * 0.01 <= duration_s; ++k) obs.update(odometry.at(k * 0.01));
  return obs;
}

TEST(VelocityBias, IsEstimatedAndNotReadAsAForce) {
  const Vec3 bias(0.02, -0.02, 0.01);
  const DisturbanceObserver obs = observe_biased_rest(DisturbanceObserverSettings{}, bias, 20.0);
  // At rest the position says v = 0: the whole velocity reading is bias.
  EXPECT_LT((obs.velocity_bias_mps() - bias).norm(), 0.002) << obs.velocity_bias_mps().transpose();
  EXPECT_LT(obs.external_force_n().norm(), 0.05) << obs.external_force_n().transpose();
}

TEST(VelocityBias, WithoutTheStateTheSameDataGiveASpuriousForce) {
  DisturbanceObserverSettings s;
  s.estimate_velocity_bias = false;
  const Vec3 bias(0.02, -0.02, 0.0);
  const DisturbanceObserver obs = observe_biased_rest(s, bias, 20.0);
  EXPECT_EQ(obs.velocity_bias_mps(), Vec3::Zero());  // pinned, never updated
  // The filter reconciles a velocity that never moves the position with a decelerating force
  // (0.1-0.2 m/s^2 on the 3.4 kg NEO): what the controllers then fight against.
  const Vec3 f = obs.external_force_n();
  EXPECT_LT(f.x(), -0.2) << f.transpose();
  EXPECT_GT(f.y(), 0.2) << f.transpose();
  // b_v stays uncoupled: zero cross-covariance with every other state.
  const auto& p = obs.covariance();
  constexpr int b = DisturbanceObserver::kVelocityBias;
  const double cross = p.block<b, 3>(0, b).cwiseAbs().maxCoeff();
  EXPECT_EQ(cross, 0.0);
}

TEST(VelocityBias, ARealForceIsNotTakenForABias) {
  // A constant force moves the position too: it must stay a force (the two are told apart by
  // the position, which a bias leaves alone).
  const VehicleParams v = neo_hexacopter();
  DisturbanceObserver obs(v, DisturbanceObserverSettings{});
  DisturbanceObserver model(v, DisturbanceObserverSettings{});
  const AttitudeCommand hover{0, 0, 0, v.hover_thrust_n()};
  obs.set_command(hover);
  model.set_command(hover);
  DisturbanceObserver::State z = DisturbanceObserver::State::Zero();
  const Vec3 force(3.0, -2.0, 1.0);
  z.segment<3>(DisturbanceObserver::kForce) = force;
  for (int k = 0; k <= 300; ++k) {
    VehicleState m;
    m.time_s = k * 0.01;
    m.position_m = z.segment<3>(0);
    m.velocity_mps = z.segment<3>(3);
    obs.update(m);
    z = model.predict_mean(z, 0.01);
  }
  EXPECT_LT((obs.external_force_n() - force).norm(), 0.05 * force.norm());
  EXPECT_LT(obs.velocity_bias_mps().norm(), 0.003) << obs.velocity_bias_mps().transpose();
}

TEST(VelocityBias, ARestartKeepsTheBiasAndTheVelocityStaysUnbiased) {
  const VehicleParams v = neo_hexacopter();
  DisturbanceObserver obs(v, DisturbanceObserverSettings{});
  obs.set_command(AttitudeCommand{0, 0, 0, v.hover_thrust_n()});
  const Vec3 bias(0.03, 0.0, -0.01);
  BiasedRestOdometry odometry(bias, 5);
  for (int k = 0; k <= 1000; ++k) obs.update(odometry.at(k * 0.01));
  const Vec3 before = obs.velocity_bias_mps();
  ASSERT_LT((before - bias).norm(), 0.003);
  VehicleState late = odometry.at(10.0 + 1.0);  // a 1 s gap > max_gap_s
  ASSERT_EQ(obs.update(late), ObserverStatus::kRestartedAfterGap);
  EXPECT_EQ(obs.velocity_bias_mps(), before);
  EXPECT_TRUE((obs.state().segment<3>(3) - (late.velocity_mps - before)).norm() < 1e-12);
}

TEST(VelocityBias, IsClampedToItsLimit) {
  DisturbanceObserverSettings s;
  s.max_velocity_bias_mps = 0.05;
  s.initial_velocity_bias_std_mps = 0.5;
  const DisturbanceObserver obs = observe_biased_rest(s, Vec3(0.3, -0.3, 0.0), 5.0);
  EXPECT_DOUBLE_EQ(obs.velocity_bias_mps().x(), 0.05);
  EXPECT_DOUBLE_EQ(obs.velocity_bias_mps().y(), -0.05);
}

TEST(VelocityBias, UpdatesAllocateNothingAndStayFinite) {
  const VehicleParams v = neo_hexacopter();
  DisturbanceObserver obs(v, DisturbanceObserverSettings{});
  obs.set_command(AttitudeCommand{0, 0, 0, v.hover_thrust_n()});
  BiasedRestOdometry odometry(Vec3(0.02, -0.02, 0.0), 3);
  obs.update(odometry.at(0.0));
  VehicleState bad = odometry.at(0.5);
  bad.velocity_mps.x() = std::nan("");
  test::AllocationScope scope;
  for (int k = 1; k <= 500; ++k) {
    // a gap (restart), a non-finite message and ordinary updates
    const double t = k * 0.01 + (k > 250 ? 1.0 : 0.0);
    obs.update(k == 100 ? bad : odometry.at(t));
  }
  EXPECT_EQ(scope.count(), 0);
  EXPECT_TRUE(obs.state().allFinite());
  EXPECT_TRUE(obs.covariance().allFinite());
}

TEST(VelocityBias, SettingsAreValidated) {
  const auto rejects = [](void (*edit)(DisturbanceObserverSettings&), const std::string& field) {
    DisturbanceObserverSettings s;
    edit(s);
    try {
      s.validate();
      ADD_FAILURE() << field << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  rejects([](DisturbanceObserverSettings& s) { s.velocity_bias_random_walk_mps = -0.001; },
          "velocity_bias_random_walk_mps");
  rejects([](DisturbanceObserverSettings& s) { s.initial_velocity_bias_std_mps = 0.0; },
          "initial_velocity_bias_std_mps");
  rejects([](DisturbanceObserverSettings& s) { s.max_velocity_bias_mps = 0.0; },
          "max_velocity_bias_mps");
}

}  // namespace
}  // namespace mavmpc
