// The stale-state watchdog: safe hover while the state is old, clean restart when it returns.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "mavmpc/control/lmpc.hpp"
#include "mavmpc/control/nmpc.hpp"
#include "mavmpc/control/pid_controller.hpp"
#include "mavmpc/control/stale_state_watchdog.hpp"
#include "mavmpc/core/config_error.hpp"
#include "test_lmpc_util.hpp"

namespace mavmpc {
namespace {

// Records what the watchdog does to the controller it guards.
class FakeController final : public Controller {
 public:
  int updates = 0;
  int resets = 0;
  std::string name() const override { return "fake"; }
  int horizon_steps() const override { return 3; }
  double horizon_dt_s() const override { return 0.1; }
  ControllerOutput update(const ControllerInput&) noexcept override {
    ++updates;
    ControllerOutput out;
    out.command = AttitudeCommand{0.1, -0.1, 0.2, 30.0};
    return out;
  }
  void reset() noexcept override { ++resets; }
};

ControllerInput input_at(double t, double age, const ReferenceHorizon* ref) {
  ControllerInput in;
  in.state.time_s = t - age;
  in.state.position_m = Vec3(0, 0, 2);
  in.state_age_s = age;
  in.reference = ref;
  return in;
}

TEST(StaleStateWatchdog, PassesFreshStatesThroughAndHoversOnStaleOnes) {
  const VehicleParams v = neo_hexacopter();
  auto fake = std::make_unique<FakeController>();
  FakeController* f = fake.get();
  StaleStateWatchdog w(std::move(fake), v, StaleStateWatchdogSettings{0.2});
  EXPECT_EQ(w.name(), "fake");
  EXPECT_EQ(w.horizon_steps(), 3);
  const ReferenceHorizon ref = lmpc_test::constant_reference(3, 0.1, Vec3(0, 0, 2));

  ControllerOutput out = w.update(input_at(0.0, 0.01, &ref));
  EXPECT_EQ(out.status, ControllerStatus::kOk);
  EXPECT_DOUBLE_EQ(out.command.thrust_n, 30.0);
  EXPECT_EQ(f->updates, 1);

  // Exactly at the timeout still counts as fresh; beyond it and NaN do not.
  out = w.update(input_at(0.2, 0.2, &ref));
  EXPECT_EQ(out.status, ControllerStatus::kOk);
  for (double age : {0.2001, 0.5, std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()}) {
    out = w.update(input_at(1.0, age, &ref));
    EXPECT_EQ(out.status, ControllerStatus::kStaleState) << age;
    EXPECT_TRUE(w.stale());
    EXPECT_EQ(out.command.roll_rad, 0.0);
    EXPECT_EQ(out.command.pitch_rad, 0.0);
    EXPECT_EQ(out.command.yaw_rate_radps, 0.0);
    EXPECT_DOUBLE_EQ(out.command.thrust_n, v.mass_kg * kGravity);
    EXPECT_TRUE(within_limits(out.command, v.limits));
  }
  EXPECT_EQ(f->updates, 2);  // never called while stale
  EXPECT_EQ(f->resets, 0);

  // Data is back: one reset, then the controller runs again.
  out = w.update(input_at(1.1, 0.01, &ref));
  EXPECT_EQ(out.status, ControllerStatus::kOk);
  EXPECT_EQ(f->resets, 1);
  EXPECT_EQ(f->updates, 3);
  EXPECT_EQ(w.recoveries(), 1);
  w.update(input_at(1.11, 0.01, &ref));
  EXPECT_EQ(f->resets, 1);  // only on the transition
}

TEST(StaleStateWatchdog, HoverThrustIsTheGivenVehiclesWeight) {
  // The vehicle the controllers believe in (e.g. with a mass fault), not the plant's.
  VehicleParams v = neo_hexacopter();
  v.mass_kg = 3.0;
  StaleStateWatchdog w(std::make_unique<FakeController>(), v, StaleStateWatchdogSettings{});
  const ControllerOutput out = w.update(input_at(1.0, 5.0, nullptr));
  EXPECT_EQ(out.status, ControllerStatus::kStaleState);
  EXPECT_DOUBLE_EQ(out.command.thrust_n, 3.0 * kGravity);
}

TEST(StaleStateWatchdog, RejectsBadSettings) {
  const VehicleParams v = neo_hexacopter();
  EXPECT_THROW(StaleStateWatchdog(nullptr, v, {}), ConfigError);
  for (double t : {0.0, -1.0, 11.0, std::numeric_limits<double>::quiet_NaN()}) {
    try {
      StaleStateWatchdog w(std::make_unique<FakeController>(), v, StaleStateWatchdogSettings{t});
      ADD_FAILURE() << t;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("stale_state_timeout_s"), std::string::npos);
    }
  }
}

// After a gap the guarded MPC answers exactly like a freshly built one: nothing from before
// the gap (warm start, plan, previous input, integrator) shapes the first command after it.
template <class Mpc, class Settings>
void expect_clean_recovery(const Settings& settings, int steps, double dt) {
  const VehicleParams v = neo_hexacopter();
  StaleStateWatchdog w(std::make_unique<Mpc>(v, settings), v, StaleStateWatchdogSettings{});
  Mpc fresh(v, settings);
  const ReferenceHorizon far = lmpc_test::constant_reference(steps, dt, Vec3(5, -3, 4));
  const ReferenceHorizon near = lmpc_test::constant_reference(steps, dt, Vec3(0.3, 0, 2));
  for (int i = 0; i < 30; ++i) w.update(input_at(0.01 * i, 0.005, &far));  // builds history
  ControllerOutput out = w.update(input_at(0.5, 0.6, &near));
  ASSERT_EQ(out.status, ControllerStatus::kStaleState);
  const ControllerInput back = input_at(0.6, 0.005, &near);
  out = w.update(back);
  const ControllerOutput expected = fresh.update(back);
  EXPECT_EQ(out.status, expected.status);
  EXPECT_DOUBLE_EQ(out.command.roll_rad, expected.command.roll_rad);
  EXPECT_DOUBLE_EQ(out.command.pitch_rad, expected.command.pitch_rad);
  EXPECT_DOUBLE_EQ(out.command.yaw_rate_radps, expected.command.yaw_rate_radps);
  EXPECT_DOUBLE_EQ(out.command.thrust_n, expected.command.thrust_n);
}

TEST(StaleStateWatchdog, LinearMpcRecoversAsIfNew) {
  expect_clean_recovery<LinearMpc>(LinearMpcSettings{}, 20, 0.1);
}
TEST(StaleStateWatchdog, NonlinearMpcRecoversAsIfNew) {
  expect_clean_recovery<NonlinearMpc>(NonlinearMpcSettings{}, 20, 0.1);
}
TEST(StaleStateWatchdog, PidRecoversAsIfNew) {
  expect_clean_recovery<PidController>(PidSettings{}, 0, 0.1);
}

}  // namespace
}  // namespace mavmpc
