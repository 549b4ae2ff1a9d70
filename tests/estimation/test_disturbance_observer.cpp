// The disturbance observer (§6): consistency of its own model, the three defects of the paper's
// public release, bad input, statistical consistency (NEES) and force estimation on the full
// simulator.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/estimation/disturbance_observer.hpp"
#include "mavmpc/experiment/closed_loop.hpp"
#include "mavmpc/experiment/controller_factory.hpp"
#include "mavmpc/experiment/scenario.hpp"

namespace mavmpc {
namespace {

using State = DisturbanceObserver::State;
using Covariance = DisturbanceObserver::Covariance;

VehicleState odometry_of(const State& z, double t) {
  VehicleState s;
  s.time_s = t;
  s.position_m = z.segment<3>(0);
  // The odometry reports the velocity plus its bias (the filter's measurement model).
  s.velocity_mps = z.segment<3>(3) + z.segment<3>(DisturbanceObserver::kVelocityBias);
  s.attitude = quaternion_from_euler({z(6), z(7), z(8)});
  return s;
}

State moving_state() {
  State z;
  z << 1.0, -2.0, 3.0,    // p
      4.0, -3.0, 0.5,     // v: fast, so the rotor drag (eq. 3b) is large
      0.2, -0.15, 0.7,    // roll, pitch, yaw
      2.0, -1.0, 0.5,     // F_ext [N]
      0.03, -0.02, 0.01;  // b_v [m/s]
  return z;
}

// Defect 1 of the release: the drag sign differed between the mean prediction and the
// covariance model. Here the transition Jacobian must be the derivative of the mean prediction.
TEST(DisturbanceObserver, CovarianceModelIsTheDerivativeOfTheMeanModel) {
  const VehicleParams v = neo_hexacopter();
  DisturbanceObserver obs(v, DisturbanceObserverSettings{});
  obs.set_command(AttitudeCommand{0.3, -0.2, 0.4, 38.0});
  const State z = moving_state();
  for (double dt : {0.01, 0.037}) {
    const Covariance phi = obs.transition_jacobian(z, dt);
    Covariance fd;
    for (int j = 0; j < DisturbanceObserver::kStateSize; ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(z(j)));
      State zp = z, zm = z;
      zp(j) += h;
      zm(j) -= h;
      fd.col(j) = (obs.predict_mean(zp, dt) - obs.predict_mean(zm, dt)) / (2 * h);
    }
    EXPECT_LT((phi - fd).cwiseAbs().maxCoeff(), 1e-7) << dt;
    // The test can fail: the drag's share of dv/dv is large against the tolerance, so a sign
    // error in the covariance model (2 k_D T dt) would be caught.
    const double drag_share = 2 * v.rotor_drag_coefficient * (38.0 / v.mass_kg) * dt;
    EXPECT_GT(drag_share, 1e3 * 1e-7);
  }
}

// Defect 2: the innovation used the old state instead of the predicted one. With a very
// accurate position sensor the estimate must land on the measurement of a moving vehicle.
TEST(DisturbanceObserver, InnovationUsesThePredictedState) {
  DisturbanceObserverSettings s;
  s.position_noise_m = 1e-6;
  s.velocity_noise_mps = 1e-6;
  DisturbanceObserver obs(neo_hexacopter(), s);
  obs.set_command(AttitudeCommand{0, 0, 0, neo_hexacopter().hover_thrust_n()});
  State z = State::Zero();
  z.segment<3>(3) = Vec3(3.0, 0.0, 0.0);  // 3 m/s along x, level
  ASSERT_EQ(obs.update(odometry_of(z, 0.0)), ObserverStatus::kInitialised);
  for (int k = 1; k <= 5; ++k) {
    const double dt = 0.05;
    z = obs.predict_mean(z, dt);  // what the vehicle (following the model) did
    EXPECT_EQ(obs.update(odometry_of(z, k * dt)), ObserverStatus::kOk);
    // An old-state innovation would leave the estimate v dt = 15 cm ahead of the measurement.
    EXPECT_NEAR(obs.state()(0), z(0), 1e-4) << k;
  }
}

// Defect 3: the calibrated force offset was never applied.
TEST(DisturbanceObserver, CalibratedForceOffsetIsApplied) {
  const VehicleParams v = neo_hexacopter();
  DisturbanceObserverSettings s;
  s.calibration_duration_s = 2.0;
  DisturbanceObserver obs(v, s);
  obs.set_command(AttitudeCommand{0, 0, 0, v.hover_thrust_n()});
  // The "truth" carries a constant bias force (e.g. a thrust-constant error).
  State z = State::Zero();
  const Vec3 bias(1.5, -0.8, 2.0);
  z.segment<3>(9) = bias;
  const double dt = 0.01;
  for (int k = 0; k <= 600; ++k) {
    obs.update(odometry_of(z, k * dt));
    z = obs.predict_mean(z, dt);
    if (k * dt < 1.99) {
      EXPECT_TRUE(obs.calibrating());
    }
  }
  EXPECT_FALSE(obs.calibrating());
  EXPECT_NEAR((obs.raw_force_n() - bias).norm(), 0.0, 0.1);  // the filter sees the bias...
  EXPECT_LT(obs.external_force_n().norm(), 0.3);             // ...and the output removes it
  EXPECT_GT(obs.force_offset_n().norm(), 0.7 * bias.norm());

  // A fixed offset from the settings is subtracted too.
  DisturbanceObserverSettings f;
  f.force_offset_n = Vec3(1, 2, 3);
  DisturbanceObserver fixed(v, f);
  fixed.update(odometry_of(State::Zero(), 0.0));
  fixed.update(odometry_of(State::Zero(), 0.01));
  EXPECT_TRUE((fixed.external_force_n() - (fixed.raw_force_n() - Vec3(1, 2, 3))).norm() < 1e-12);
}

TEST(DisturbanceObserver, RejectsNonFiniteAndOutOfOrderOdometryLeavingTheFilterUntouched) {
  DisturbanceObserver obs(neo_hexacopter(), DisturbanceObserverSettings{});
  State z = moving_state();
  obs.update(odometry_of(z, 0.0));
  obs.update(odometry_of(z, 0.01));
  const State z0 = obs.state();
  const Covariance p0 = obs.covariance();
  VehicleState bad = odometry_of(z, 0.02);
  bad.velocity_mps.y() = std::nan("");
  EXPECT_EQ(obs.update(bad), ObserverStatus::kRejectedNonFinite);
  bad = odometry_of(z, std::nan(""));
  EXPECT_EQ(obs.update(bad), ObserverStatus::kRejectedNonFinite);
  EXPECT_EQ(obs.update(odometry_of(z, 0.005)), ObserverStatus::kRejectedOutOfOrder);
  EXPECT_EQ(obs.update(odometry_of(z, 0.01)), ObserverStatus::kRejectedOutOfOrder);
  EXPECT_EQ(obs.state(), z0);
  EXPECT_EQ(obs.covariance(), p0);
  EXPECT_EQ(obs.time_s(), 0.01);
  obs.set_command(AttitudeCommand{std::nan(""), 0, 0, 30});  // ignored
  EXPECT_NE(obs.update(odometry_of(z, 0.02)), ObserverStatus::kRejectedNonFinite);
  EXPECT_TRUE(obs.state().allFinite());
}

TEST(DisturbanceObserver, BrokenCovarianceIsRepairedAndReported) {
  DisturbanceObserver obs(neo_hexacopter(), DisturbanceObserverSettings{});
  obs.update(odometry_of(State::Zero(), 0.0));
  Covariance p = Covariance::Identity() * 1e-3;
  p(0, 5) = 0.5;  // asymmetric and indefinite
  p(10, 10) = -2.0;
  obs.set_state(State::Zero(), p, 0.0);
  EXPECT_EQ(obs.update(odometry_of(State::Zero(), 0.01)), ObserverStatus::kCovarianceRepaired);
  const Covariance& r = obs.covariance();
  EXPECT_LT((r - r.transpose()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Covariance>(r).eigenvalues().minCoeff(), 0.0);
  EXPECT_EQ(obs.repairs(), 1);
  EXPECT_EQ(obs.update(odometry_of(State::Zero(), 0.02)), ObserverStatus::kOk);
}

TEST(DisturbanceObserver, AGapRestartsTheStateButKeepsTheForce) {
  const VehicleParams v = neo_hexacopter();
  DisturbanceObserver obs(v, DisturbanceObserverSettings{});
  obs.set_command(AttitudeCommand{0, 0, 0, v.hover_thrust_n()});
  State z = State::Zero();
  z.segment<3>(9) = Vec3(3, 0, 0);
  for (int k = 0; k <= 300; ++k) {
    obs.update(odometry_of(z, k * 0.01));
    z = obs.predict_mean(z, 0.01);
  }
  const Vec3 before = obs.external_force_n();
  EXPECT_NEAR(before.x(), 3.0, 0.2);
  EXPECT_EQ(obs.update(odometry_of(z, 3.0 + 1.0)), ObserverStatus::kRestartedAfterGap);
  EXPECT_EQ(obs.external_force_n(), before);
}

// Normalised estimation error squared on data generated by the filter's own model with the
// filter's own noise: the filter must be statistically consistent.
TEST(DisturbanceObserver, NeesStaysInsideItsChiSquareBounds) {
  const VehicleParams v = neo_hexacopter();
  DisturbanceObserverSettings s;
  DisturbanceObserver model(v, s);
  const AttitudeCommand cmd{0.05, -0.03, 0.1, v.hover_thrust_n() * 1.02};
  model.set_command(cmd);
  const double dt = 0.01;
  constexpr int n = DisturbanceObserver::kStateSize;
  Eigen::Matrix<double, n, 1> q;
  q << Vec3::Constant(std::pow(s.position_process_noise, 2)),
      Vec3::Constant(std::pow(s.velocity_process_noise, 2)),
      Vec3::Constant(std::pow(s.attitude_process_noise, 2)),
      Vec3::Constant(std::pow(s.force_random_walk_n, 2)),
      Vec3::Constant(std::pow(s.velocity_bias_random_walk_mps, 2));
  const Eigen::Matrix<double, 9, 1> r =
      (Eigen::Matrix<double, 9, 1>() << Vec3::Constant(s.position_noise_m),
       Vec3::Constant(s.velocity_noise_mps), Vec3::Constant(s.attitude_noise_rad))
          .finished();
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01;
  const int runs = 60, steps = 400;
  double nees_sum = 0.0;
  for (int run = 0; run < runs; ++run) {
    DisturbanceObserver obs(v, s);
    obs.set_command(cmd);
    State z = State::Zero();
    z.segment<3>(9) = Vec3(1, -1, 0.5);
    z.segment<3>(DisturbanceObserver::kVelocityBias) = Vec3(0.02, -0.01, 0.0);
    for (int k = 0; k <= steps; ++k) {
      State meas_state = z;
      for (int i = 0; i < 9; ++i) meas_state(i) += r(i) * n01(rng);
      obs.update(odometry_of(meas_state, k * dt));
      if (k == steps) {
        State e = obs.state() - z;
        e(8) = wrap_angle(e(8));
        nees_sum += e.dot(obs.covariance().ldlt().solve(e));
      }
      z = model.predict_mean(z, dt);
      for (int i = 0; i < n; ++i) z(i) += std::sqrt(q(i) * dt) * n01(rng);
    }
  }
  // runs * mean NEES ~ chi-square with n runs dof: 99 % two-sided bounds.
  const double mean = nees_sum / runs;
  const double half_width = 2.576 * std::sqrt(2.0 * n / runs);
  EXPECT_GT(mean, n - half_width);
  EXPECT_LT(mean, n + half_width);
}

TEST(DisturbanceObserver, SettingsAreValidated) {
  DisturbanceObserverSettings s;
  s.velocity_noise_mps = 0.0;
  EXPECT_THROW(DisturbanceObserver(neo_hexacopter(), s), ConfigError);
  IntegralActionSettings i;
  i.ball_radius_m = -1;
  EXPECT_THROW(PositionIntegralAction(3.0, i), ConfigError);
}

TEST(PositionIntegralAction, IntegratesOnlyInsideTheBallAndIsClamped) {
  IntegralActionSettings s;
  s.enabled = true;
  s.gain_per_s2 = 1.0;
  s.ball_radius_m = 0.5;
  s.limit_n = 2.0;
  PositionIntegralAction ia(2.0, s);
  EXPECT_NEAR(ia.update(Vec3(0.1, 0, 0), 0.5).x(), 2.0 * 1.0 * 0.1 * 0.1, 1e-12);  // dt capped
  EXPECT_EQ(ia.update(Vec3(1.0, 0, 0), 0.1), ia.force_n());  // outside the ball: frozen
  for (int k = 0; k < 1000; ++k) ia.update(Vec3(0.3, -0.3, 0), 0.1);
  EXPECT_NEAR(ia.force_n().x(), 2.0, 1e-12);
  EXPECT_NEAR(ia.force_n().y(), -2.0, 1e-12);
  s.enabled = false;
  PositionIntegralAction off(2.0, s);
  EXPECT_EQ(off.update(Vec3(0.1, 0, 0), 0.1).norm(), 0.0);
}

// On the full simulator: a constant external force is estimated within 5 % in under 2 s.
TEST(DisturbanceObserverClosedLoop, ConstantForceIsEstimatedWithinFivePercentInTwoSeconds) {
  const Scenario s =
      parse_scenario_yaml(R"(vehicle: ../vehicles/neo.yaml
duration_s: 6
trajectory: {type: hover, position_m: [0, 0, 1]}
disturbance: {force_n: [4.0, -3.0, 2.0]}
)",
                          "force.yaml", std::string(MAVMPC_SOURCE_DIR) + "/config/scenarios/");
  auto pid = make_controller("pid", s);
  const RunResult r = run_closed_loop(s, *pid);
  ASSERT_FALSE(r.summary.crashed);
  const Vec3 truth(4.0, -3.0, 2.0);
  double converged_at = -1.0;
  for (const TickRecord& t : r.ticks) {
    EXPECT_TRUE((t.external_force_true_n - truth).norm() < 1e-9);  // no wind: only the force
    const bool inside = (t.external_force_est_n - truth).norm() < 0.05 * truth.norm();
    if (inside && converged_at < 0) converged_at = t.time_s;
    if (!inside) converged_at = -1.0;
  }
  EXPECT_GE(converged_at, 0.0);
  EXPECT_LT(converged_at, 2.0);
}

}  // namespace
}  // namespace mavmpc

namespace mavmpc {
namespace {

// Time steps come from the odometry stamps: jittered stamps and dropped messages (up to a few
// consecutive ones) still give the force, because prediction and Q both scale with dt.
TEST(DisturbanceObserver, JitterAndDroppedMessagesStillGiveTheForce) {
  const VehicleParams v = neo_hexacopter();
  DisturbanceObserver obs(v, DisturbanceObserverSettings{});
  obs.set_command(AttitudeCommand{0, 0, 0, v.hover_thrust_n()});
  DisturbanceObserver model(v, DisturbanceObserverSettings{});
  model.set_command(AttitudeCommand{0, 0, 0, v.hover_thrust_n()});
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(-0.004, 0.004);
  std::uniform_int_distribution<int> drop(0, 9);
  State z = State::Zero();
  const Vec3 force(3.0, -2.0, 1.0);
  z.segment<3>(9) = force;
  double t = 0.0;
  int delivered = 0;
  while (t < 6.0) {
    const double dt = 0.01 + jitter(rng);
    z = model.predict_mean(z, dt);
    t += dt;
    if (drop(rng) < 3) continue;  // 30 % of the messages never arrive
    const ObserverStatus s = obs.update(odometry_of(z, t));
    EXPECT_NE(s, ObserverStatus::kRejectedOutOfOrder);
    ++delivered;
  }
  EXPECT_GT(delivered, 300);
  EXPECT_LT((obs.external_force_n() - force).norm(), 0.05 * force.norm());
}

}  // namespace
}  // namespace mavmpc
