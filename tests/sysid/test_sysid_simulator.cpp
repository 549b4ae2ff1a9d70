// Identification on the full simulator (MultirotorSim with the NEO's own attitude controller):
// fit quality, Table 2 values, poor excitation, and closed-loop equivalence of the identified
// model for the linear MPC on the step scenario.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mavmpc/control/lmpc.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/experiment/closed_loop.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "mavmpc/sysid/attitude_sysid.hpp"
#include "mavmpc/sysid/excitation.hpp"

namespace mavmpc {
namespace {

std::string source_dir() { return MAVMPC_SOURCE_DIR; }

VehicleParams neo() { return load_vehicle_file(source_dir() + "/config/vehicles/neo.yaml"); }

bool has_warning(const AxisFit& f, SysidWarningKind kind) {
  for (const auto& w : f.warnings) {
    if (w.kind == kind) return true;
  }
  return false;
}

TEST(Excitation, SignalShapes) {
  ExcitationSettings s;
  s.amplitude_rad = 0.1;
  s.step_hold_s = 1.0;
  s.duration_s = 8.0;
  s.signal = ExcitationSignal::kSteps;
  EXPECT_EQ(excitation_value(s, 0.5), 0.1);
  EXPECT_EQ(excitation_value(s, 1.5), 0.0);
  EXPECT_EQ(excitation_value(s, 2.5), -0.1);
  EXPECT_EQ(excitation_value(s, 3.5), 0.0);
  EXPECT_EQ(excitation_value(s, -0.1), 0.0);
  EXPECT_EQ(excitation_value(s, 8.1), 0.0);
  s.signal = ExcitationSignal::kDoublets;
  EXPECT_EQ(excitation_value(s, 0.5), 0.1);
  EXPECT_EQ(excitation_value(s, 1.5), -0.1);
  EXPECT_EQ(excitation_value(s, 2.5), 0.0);
  s.signal = ExcitationSignal::kChirp;
  double peak = 0.0;
  for (double t = 0.0; t < 8.0; t += 0.001) peak = std::max(peak, std::abs(excitation_value(s, t)));
  EXPECT_NEAR(peak, 0.1, 1e-4);
  EXPECT_NEAR(excitation_value(s, 0.0), 0.0, 1e-15);
  s.signal = ExcitationSignal::kPrbs;
  s.duration_s = 511 * s.prbs_bit_s;
  int plus = 0, minus = 0, changes = 0;
  double last = 0.0;
  for (int i = 0; i < 511; ++i) {
    const double v = excitation_value(s, (i + 0.5) * s.prbs_bit_s);
    ASSERT_EQ(std::abs(v), 0.1);
    (v > 0 ? plus : minus)++;
    if (i > 0 && v != last) ++changes;
    last = v;
  }
  // A maximum-length sequence: 256 ones and 255 zeros per period.
  EXPECT_EQ(std::abs(plus - minus), 1);
  EXPECT_GT(changes, 200);
  EXPECT_EQ(excitation_signal_from_string("chirp"), ExcitationSignal::kChirp);
  EXPECT_THROW(excitation_signal_from_string("sine"), ConfigError);
  s.amplitude_rad = 0.0;
  EXPECT_THROW(s.validate(), ConfigError);
  s.amplitude_rad = 0.1;
  s.log_rate_hz = 300.0;  // does not divide the 1 kHz simulation rate
  EXPECT_THROW(s.validate(), ConfigError);
  s.log_rate_hz = 100.0;
  EXPECT_NO_THROW(s.validate());
}

TEST(SimulateAttitudeLog, LogsCommandsAndHoverThrust) {
  ExcitationSettings s;
  s.duration_s = 4.0;
  s.use_odometry = false;
  const VehicleParams v = neo();
  const AttitudeLog log = simulate_attitude_log(v, s, 1);
  ASSERT_EQ(log.size(), static_cast<std::size_t>(std::lround(s.total_duration_s() * 100)));
  EXPECT_NEAR(log.time_s[1] - log.time_s[0], 0.01, 1e-12);
  // Roll segment first (pitch held level), pitch second (roll held level).
  const std::size_t in_roll = 150, in_pitch = 650;
  EXPECT_EQ(log.roll_cmd_rad[in_roll], s.amplitude_rad);
  EXPECT_EQ(log.pitch_cmd_rad[in_roll], 0.0);
  EXPECT_EQ(log.roll_cmd_rad[in_pitch], 0.0);
  EXPECT_EQ(log.pitch_cmd_rad[in_pitch], s.amplitude_rad);
  EXPECT_NEAR(log.thrust_n[0], v.hover_thrust_n(), 1e-9);
  EXPECT_NEAR(log.thrust_n[in_roll], v.hover_thrust_n() / std::cos(s.amplitude_rad), 1e-9);
  EXPECT_GT(log.roll_rad[in_roll + 40], 0.8 * s.amplitude_rad);  // it responded
  // Deterministic for a seed.
  const AttitudeLog again = simulate_attitude_log(v, s, 1);
  EXPECT_EQ(again.roll_rad, log.roll_rad);
}

/// NRMSE fit of the identified model's prediction against the true (noise-free) attitude of a
/// fresh validation flight (doublets, another seed): model quality without the sensor noise.
void expect_predicts_validation_flight(const VehicleParams& v, const AttitudeIdentification& id,
                                       double min_fit, const char* label) {
  ExcitationSettings val;
  val.signal = ExcitationSignal::kDoublets;
  val.use_odometry = false;
  const AttitudeLog truth = simulate_attitude_log(v, val, 99);
  const double ts = truth.time_s[1] - truth.time_s[0];
  const std::vector<double> roll = simulate_first_order(
      truth.roll_cmd_rad, ts, id.roll.gain, id.roll.time_constant_s, id.roll.delay_s, 0.0);
  const std::vector<double> pitch = simulate_first_order(
      truth.pitch_cmd_rad, ts, id.pitch.gain, id.pitch.time_constant_s, id.pitch.delay_s, 0.0);
  const double fit_roll = nrmse_fit_percent(truth.roll_rad, roll);
  const double fit_pitch = nrmse_fit_percent(truth.pitch_rad, pitch);
  std::printf("  %s: validation fit against the true attitude: roll %.1f %%, pitch %.1f %%\n",
              label, fit_roll, fit_pitch);
  EXPECT_GT(fit_roll, min_fit) << label;
  EXPECT_GT(fit_pitch, min_fit) << label;
}

TEST(SysidOnSimulator, NeoStepsMatchTable2AndPredictTheResponse) {
  // Steps held 2 s, 5 deg, from noisy odometry (0.2 deg), no delay: the procedure behind the
  // paper's Table 2 (tau_phi 0.1901 s, tau_theta 0.1721 s, k_phi 0.91, k_theta 0.96).
  const VehicleParams v = neo();
  ExcitationSettings s;
  s.signal = ExcitationSignal::kSteps;
  s.step_hold_s = 2.0;
  s.duration_s = 16.0;
  const AttitudeIdentification id = identify_attitude_model(simulate_attitude_log(v, s, 1));
  std::printf(
      "NEO steps: roll k %.4f +- %.4f tau %.4f +- %.4f fit %.1f %% | pitch k %.4f +- "
      "%.4f tau %.4f +- %.4f fit %.1f %%\n",
      id.roll.gain, id.roll.gain_ci95, id.roll.time_constant_s, id.roll.time_constant_ci95_s,
      id.roll.fit_percent, id.pitch.gain, id.pitch.gain_ci95, id.pitch.time_constant_s,
      id.pitch.time_constant_ci95_s, id.pitch.fit_percent);
  EXPECT_FALSE(id.has_warnings());
  EXPECT_NEAR(id.roll.time_constant_s, 0.1901, 0.1 * 0.1901);
  EXPECT_NEAR(id.pitch.time_constant_s, 0.1721, 0.1 * 0.1721);
  EXPECT_NEAR(id.roll.gain, 0.91, 0.05 * 0.91);
  EXPECT_NEAR(id.pitch.gain, 0.96, 0.05 * 0.96);
  // In-sample fit on the noisy measurement is capped by the sensor noise; against the truth of
  // an independent flight the model must predict more than 90 %.
  EXPECT_GT(id.roll.fit_percent, 85.0);
  EXPECT_GT(id.pitch.fit_percent, 85.0);
  expect_predicts_validation_flight(v, id, 90.0, "steps");
}

TEST(SysidOnSimulator, EverySignalWithDelayPredictsTheResponse) {
  // With a delay the first-order model matches the (higher-order) loop better: tau shrinks and
  // d takes up the rest, so the mean lag tau + d stays near Table 2's tau.
  const VehicleParams v = neo();
  for (ExcitationSignal sig : {ExcitationSignal::kSteps, ExcitationSignal::kDoublets,
                               ExcitationSignal::kChirp, ExcitationSignal::kPrbs}) {
    ExcitationSettings s;
    s.signal = sig;
    SysidSettings fit;
    fit.fit_delay = true;
    const AttitudeIdentification id = identify_attitude_model(simulate_attitude_log(v, s, 2), fit);
    std::printf(
        "NEO %s (delay fitted): roll k %.4f tau %.4f d %.4f fit %.1f %% | pitch k %.4f "
        "tau %.4f d %.4f fit %.1f %%\n",
        to_string(sig), id.roll.gain, id.roll.time_constant_s, id.roll.delay_s, id.roll.fit_percent,
        id.pitch.gain, id.pitch.time_constant_s, id.pitch.delay_s, id.pitch.fit_percent);
    EXPECT_NEAR(id.roll.gain, 0.91, 0.05 * 0.91) << to_string(sig);
    EXPECT_NEAR(id.pitch.gain, 0.96, 0.05 * 0.96) << to_string(sig);
    EXPECT_NEAR(id.roll.time_constant_s + id.roll.delay_s, 0.1901, 0.1 * 0.1901) << to_string(sig);
    EXPECT_NEAR(id.pitch.time_constant_s + id.pitch.delay_s, 0.1721, 0.1 * 0.1721)
        << to_string(sig);
    EXPECT_GT(id.roll.delay_s, 0.0) << to_string(sig);
    expect_predicts_validation_flight(v, id, 90.0, to_string(sig));
  }
}

TEST(SysidOnSimulator, TrueStateFitIsAbove90Percent) {
  // Without sensor noise the in-sample fit measures only the first-order model's error.
  ExcitationSettings s;
  s.use_odometry = false;
  const AttitudeIdentification id = identify_attitude_model(simulate_attitude_log(neo(), s, 1));
  EXPECT_GT(id.roll.fit_percent, 90.0);
  EXPECT_GT(id.pitch.fit_percent, 90.0);
}

// Odometry latency is not attitude-loop delay: each message is logged at the time it
// describes, so the fitted delay is the loop's alone, the same with 40 ms of sensor latency as
// with none (logged at its arrival, the message would add its 40 ms to delay_s, and the state
// predictor, which brings the stamps forward itself, would then compensate them twice).
TEST(SysidOnSimulator, OdometryLatencyDoesNotEnterTheFittedDelay) {
  ExcitationSettings s;
  s.sensor.latency_s = 0.0;
  SysidSettings fit;
  fit.fit_delay = true;
  const AttitudeIdentification prompt =
      identify_attitude_model(simulate_attitude_log(neo(), s, 2), fit);
  s.sensor.latency_s = 0.04;
  const AttitudeLog late_log = simulate_attitude_log(neo(), s, 2);
  const AttitudeIdentification late = identify_attitude_model(late_log, fit);
  EXPECT_GT(prompt.roll.delay_s, 0.03);  // the loop's own lag, seen as a delay
  EXPECT_NEAR(late.roll.delay_s, prompt.roll.delay_s, 0.003);
  EXPECT_NEAR(late.pitch.delay_s, prompt.pitch.delay_s, 0.003);
  EXPECT_NEAR(late.roll.gain, prompt.roll.gain, 0.01);
  // The last 40 ms, which no message describes yet, are not in the log.
  EXPECT_NEAR(late_log.time_s.back(), s.total_duration_s() - 0.04, 0.011);
  // With jittered latency (stamps out of order) the messages are put back in time order: the
  // logged attitude (noise off) is the true one at each tick up to the interpolation between
  // irregular stamps: measured 1.05e-3 rad at worst; in arrival order it would be 2.1e-3.
  s.sensor.latency_s = 0.01;
  s.sensor.latency_jitter_s = 0.03;
  s.sensor.attitude_noise_rad = 0.0;
  const AttitudeLog jittered = simulate_attitude_log(neo(), s, 2);
  s.use_odometry = false;
  const AttitudeLog truth = simulate_attitude_log(neo(), s, 2);
  double worst = 0.0;
  for (std::size_t i = 0; i < jittered.time_s.size(); ++i) {
    worst = std::max(worst, std::abs(jittered.roll_rad[i] - truth.roll_rad[i]));
  }
  EXPECT_LT(worst, 1.5e-3);
}

TEST(SysidOnSimulator, TinyExcitationRaisesTheWarning) {
  ExcitationSettings s;
  s.amplitude_rad = 0.02 * kPi / 180.0;  // 0.02 deg against 0.2 deg of odometry noise
  const AttitudeIdentification id = identify_attitude_model(simulate_attitude_log(neo(), s, 3));
  EXPECT_TRUE(id.has_warnings());
  EXPECT_TRUE(has_warning(id.roll, SysidWarningKind::kConstantCommand));
  EXPECT_TRUE(has_warning(id.roll, SysidWarningKind::kLowSignalToNoise));
}

TEST(SysidOnSimulator, LmpcWithIdentifiedModelTracksTheStepLikeTheFileValues) {
  Scenario scenario = load_scenario_file(source_dir() + "/config/scenarios/step_x.yaml");
  const AttitudeIdentification id =
      identify_attitude_model(simulate_attitude_log(scenario.vehicle, ExcitationSettings{}, 1));
  VehicleParams identified = scenario.vehicle;
  identified.attitude_model = id.attitude_model();

  // The plant is the same simulator in both runs; only the controller's model differs.
  LinearMpc file_mpc(scenario.vehicle, LinearMpcSettings{});
  LinearMpc id_mpc(identified, LinearMpcSettings{});
  const RunResult a = run_closed_loop(scenario, file_mpc);
  const RunResult b = run_closed_loop(scenario, id_mpc);
  ASSERT_FALSE(a.summary.crashed);
  ASSERT_FALSE(b.summary.crashed);
  ASSERT_TRUE(a.summary.step.has_value());
  ASSERT_TRUE(b.summary.step.has_value());
  const StepMetrics& sa = *a.summary.step;
  const StepMetrics& sb = *b.summary.step;
  std::printf(
      "step_x LMPC: file model rise %.3f s overshoot %.2f %% | identified rise %.3f s "
      "overshoot %.2f %%\n",
      sa.rise_time_s, sa.overshoot_pct, sb.rise_time_s, sb.overshoot_pct);
  EXPECT_TRUE(sa.rose);
  EXPECT_TRUE(sb.rose);
  EXPECT_NEAR(sb.rise_time_s, sa.rise_time_s, 0.05 * sa.rise_time_s + 0.02);
  EXPECT_NEAR(sb.overshoot_pct, sa.overshoot_pct, 1.0);
  EXPECT_NEAR(b.summary.rmse.xyz, a.summary.rmse.xyz, 0.05 * a.summary.rmse.xyz);
}

}  // namespace
}  // namespace mavmpc
