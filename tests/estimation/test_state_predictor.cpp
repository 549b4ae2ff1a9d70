// The state predictor against an independent integration of the same model: the reduced plant
// (AttitudeLoopPlant, RK4 at 1 kHz) driven by the commands the predictor was told about, shifted
// by the delay, must end where the predictor says; plus its limits, its pass-through when off,
// and no allocation.
#include <gtest/gtest.h>

#include <cmath>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/estimation/state_predictor.hpp"
#include "mavmpc/sim/attitude_loop_plant.hpp"
#include "support/allocation_counter.hpp"

namespace mavmpc {
namespace {

constexpr double kTick = 0.01;

AttitudeCommand command_at(int k, double mass_kg) {
  // A varied but smooth command sequence (roll/pitch sweeps, a thrust change, a yaw rate).
  const double t = k * kTick;
  return AttitudeCommand{0.2 * std::sin(3.0 * t), -0.15 * std::cos(2.0 * t), 0.4 * std::sin(t),
                         mass_kg * (kGravity + 1.5 * std::sin(5.0 * t))};
}

// Flies the reduced plant with commands sent every tick that act delay_s later, and feeds the
// same commands to the predictor; returns the plant state at `t_odometry` and at `t_target`.
void fly(const VehicleParams& v, double delay_s, double t_odometry, double t_target,
         StatePredictor* predictor, VehicleState* at_odometry, VehicleState* at_target,
         const Vec3& force_n) {
  AttitudeLoopPlant plant(v);
  VehicleState start;
  start.position_m = Vec3(1.0, -2.0, 3.0);
  start.velocity_mps = Vec3(0.5, 0.2, -0.1);
  plant.reset(start);
  plant.set_external_force(force_n);
  const AttitudeCommand hover{0.0, 0.0, 0.0, v.hover_thrust_n()};
  predictor->reset(hover);
  plant.set_command(hover);
  const int delay_steps = static_cast<int>(std::lround(delay_s / plant.step_s()));
  const int per_tick = static_cast<int>(std::lround(kTick / plant.step_s()));
  const int total = static_cast<int>(std::lround(t_target / plant.step_s()));
  const int odo_step = static_cast<int>(std::lround(t_odometry / plant.step_s()));
  for (int i = 0; i <= total; ++i) {
    if (i == odo_step) *at_odometry = plant.state();
    if (i == total) *at_target = plant.state();
    // Every command sent at a tick goes into the history (those sent after t_target - delay
    // act after the target and cannot matter).
    if (i % per_tick == 0)
      predictor->record_command((i / per_tick) * kTick, command_at(i / per_tick, v.mass_kg));
    // The plant acts on the command sent delay_steps ago.
    const int j = i - delay_steps;
    if (j >= 0 && j % per_tick == 0) plant.set_command(command_at(j / per_tick, v.mass_kg));
    plant.step();
  }
}

TEST(StatePredictor, MatchesAnIndependentIntegrationThroughTheSentCommands) {
  for (const double delay : {0.0, 0.04}) {
    VehicleParams v = neo_hexacopter();
    v.attitude_model.delay_s = delay;
    StatePredictor predictor(v, StatePredictorSettings{}, kTick);
    VehicleState at_odo, at_target;
    const Vec3 force(1.0, -0.5, 0.3);
    fly(v, delay, 0.5, 0.5 + 0.025 + delay, &predictor, &at_odo, &at_target, force);
    const VehicleState p = predictor.predict(at_odo, 0.5 + 0.025 + delay, force);
    // The prediction moves the state by centimetres; it must land within micrometres.
    EXPECT_GT((at_target.position_m - at_odo.position_m).norm(), 0.01);
    EXPECT_NEAR((p.position_m - at_target.position_m).norm(), 0.0, 1e-6) << "delay " << delay;
    EXPECT_NEAR((p.velocity_mps - at_target.velocity_mps).norm(), 0.0, 1e-5) << "delay " << delay;
    EXPECT_NEAR(p.attitude.angularDistance(at_target.attitude), 0.0, 1e-5) << "delay " << delay;
    EXPECT_DOUBLE_EQ(p.time_s, 0.5 + 0.025 + delay);
  }
}

TEST(StatePredictor, CommandActingAtHonoursTheDelay) {
  VehicleParams v = neo_hexacopter();
  v.attitude_model.delay_s = 0.03;
  StatePredictor predictor(v, StatePredictorSettings{}, kTick);
  const AttitudeCommand a{0.1, 0.0, 0.0, 30.0}, b{0.2, 0.0, 0.0, 31.0}, init{0, 0, 0, 33.5};
  predictor.reset(init);
  predictor.record_command(1.00, a);
  predictor.record_command(1.01, b);
  EXPECT_DOUBLE_EQ(predictor.command_acting_at(1.029).roll_rad, 0.0);  // still the initial one
  EXPECT_DOUBLE_EQ(predictor.command_acting_at(1.030).roll_rad, 0.1);
  EXPECT_DOUBLE_EQ(predictor.command_acting_at(1.039).roll_rad, 0.1);
  EXPECT_DOUBLE_EQ(predictor.command_acting_at(1.040).roll_rad, 0.2);
  EXPECT_DOUBLE_EQ(predictor.command_acting_at(5.0).roll_rad, 0.2);
}

TEST(StatePredictor, DisabledOrNonFiniteInputPassesTheOdometryThrough) {
  StatePredictorSettings off;
  off.enabled = false;
  const VehicleParams v = neo_hexacopter();
  StatePredictor predictor(v, off, kTick);
  VehicleState s;
  s.time_s = 1.0;
  s.velocity_mps = Vec3(3.0, 0.0, 0.0);
  const VehicleState out = predictor.predict(s, 1.05, Vec3::Zero());
  EXPECT_EQ(out.position_m, s.position_m);
  EXPECT_EQ(out.time_s, 1.0);
  StatePredictor on(v, StatePredictorSettings{}, kTick);
  const VehicleState moved = on.predict(s, 1.05, Vec3::Zero());
  EXPECT_NEAR(moved.position_m.x(), 0.15, 1e-3);  // 3 m/s for 50 ms, hover thrust, little drag
  EXPECT_EQ(on.predict(s, std::nan(""), Vec3::Zero()).position_m, s.position_m);
  EXPECT_EQ(on.predict(s, 1.05, Vec3(std::nan(""), 0, 0)).position_m, s.position_m);
}

TEST(StatePredictor, PredictsNoFurtherThanMaxPrediction) {
  StatePredictorSettings st;
  st.max_prediction_s = 0.1;
  StatePredictor predictor(neo_hexacopter(), st, kTick);
  VehicleState s;
  s.time_s = 2.0;
  s.velocity_mps = Vec3(0.0, 1.0, 0.0);
  const VehicleState out = predictor.predict(s, 3.0, Vec3::Zero());  // a 1 s old message
  EXPECT_DOUBLE_EQ(out.time_s, 2.1);
  EXPECT_NEAR(out.position_m.y(), 0.1, 2e-3);
}

TEST(StatePredictor, RejectsAHistoryTooShortForTheDelay) {
  StatePredictorSettings st;
  st.max_prediction_s = 1.0;
  VehicleParams v = neo_hexacopter();
  v.attitude_model.delay_s = 0.5;
  EXPECT_THROW(StatePredictor(v, st, 0.001), ConfigError);
  st.max_prediction_s = 0.0;
  EXPECT_THROW(StatePredictor(neo_hexacopter(), st, kTick), ConfigError);
}

TEST(StatePredictor, RecordAndPredictDoNotAllocate) {
  VehicleParams v = neo_hexacopter();
  v.attitude_model.delay_s = 0.04;
  StatePredictor predictor(v, StatePredictorSettings{}, kTick);
  VehicleState s;
  double sink = 0.0;
  test::AllocationScope scope;
  for (int k = 0; k < 1000; ++k) {  // wraps the history several times
    predictor.record_command(k * kTick, command_at(k, v.mass_kg));
    s.time_s = k * kTick - 0.02;
    sink += predictor.predict(s, k * kTick + 0.04, Vec3(0.5, 0, 0)).position_m.x();
  }
  EXPECT_EQ(scope.count(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace mavmpc
