// The observer's innovation gate: a 1 m spike is rejected without touching the filter; a real
// jump (the data insisting) is accepted after outlier_max_consecutive messages.
#include <gtest/gtest.h>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/estimation/disturbance_observer.hpp"

namespace mavmpc {
namespace {

VehicleState hover_at(const Vec3& p, double t) {
  VehicleState s;
  s.time_s = t;
  s.position_m = p;
  return s;
}

DisturbanceObserver hovering_observer(const DisturbanceObserverSettings& settings, int messages) {
  const VehicleParams v = neo_hexacopter();
  DisturbanceObserver obs(v, settings);
  obs.set_command(AttitudeCommand{0, 0, 0, v.hover_thrust_n()});
  for (int k = 0; k < messages; ++k) obs.update(hover_at(Vec3(0, 0, 2), 0.01 * k));
  return obs;
}

TEST(OutlierGate, ASingleOneMetreSpikeIsRejectedAndLeavesTheFilterUntouched) {
  DisturbanceObserver obs = hovering_observer(DisturbanceObserverSettings{}, 100);
  const auto z0 = obs.state();
  const auto p0 = obs.covariance();
  const double t0 = obs.time_s();
  for (const Vec3& spike : {Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0.1, 0, 0)}) {
    EXPECT_EQ(obs.update(hover_at(Vec3(0, 0, 2) + spike, t0 + 0.01)),
              ObserverStatus::kRejectedOutlier)
        << spike.transpose();
    EXPECT_EQ(obs.state(), z0);
    EXPECT_EQ(obs.covariance(), p0);
    EXPECT_EQ(obs.time_s(), t0);
  }
  EXPECT_EQ(obs.outliers_rejected(), 4);
  // The next good message is used as usual (predicted over the longer interval).
  EXPECT_EQ(obs.update(hover_at(Vec3(0, 0, 2), t0 + 0.02)), ObserverStatus::kOk);
  // Within the gate: 1 cm after 2 mm noise is about 3 sigma and is not an outlier.
  EXPECT_EQ(obs.update(hover_at(Vec3(0.01, 0, 2), t0 + 0.03)), ObserverStatus::kOk);
}

TEST(OutlierGate, APersistentJumpIsAcceptedAfterTheConsecutiveLimit) {
  DisturbanceObserverSettings s;
  s.outlier_max_consecutive = 3;
  DisturbanceObserver obs = hovering_observer(s, 100);
  const double t0 = obs.time_s();
  const Vec3 moved(1, 0, 2);
  for (int k = 1; k <= 3; ++k) {
    EXPECT_EQ(obs.update(hover_at(moved, t0 + 0.01 * k)), ObserverStatus::kRejectedOutlier);
  }
  EXPECT_EQ(obs.update(hover_at(moved, t0 + 0.04)), ObserverStatus::kRestartedAfterGap);
  EXPECT_NEAR((obs.state().head<3>() - moved).norm(), 0.0, 1e-12);
  EXPECT_EQ(obs.update(hover_at(moved, t0 + 0.05)), ObserverStatus::kOk);
}

TEST(OutlierGate, ZeroDisablesTheGate) {
  DisturbanceObserverSettings s;
  s.outlier_gate_sigma = 0.0;
  DisturbanceObserver obs = hovering_observer(s, 100);
  EXPECT_EQ(obs.update(hover_at(Vec3(1, 0, 2), obs.time_s() + 0.01)), ObserverStatus::kOk);
  EXPECT_EQ(obs.outliers_rejected(), 0);
}

TEST(OutlierGate, SettingsAreValidated) {
  DisturbanceObserverSettings s;
  s.outlier_gate_sigma = -1.0;
  EXPECT_THROW(s.validate(), ConfigError);
  s = DisturbanceObserverSettings{};
  s.outlier_max_consecutive = 0;
  EXPECT_THROW(s.validate(), ConfigError);
}

}  // namespace
}  // namespace mavmpc
