// First-order fit (eq. 5) on synthetic data: recovery of k, tau and delay under noise,
// warnings on poor excitation, the vehicle-file snippet and the JSON.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/model/vehicle_params.hpp"
#include "mavmpc/sysid/attitude_sysid.hpp"

namespace mavmpc {
namespace {

constexpr double kTs = 0.01;

/// Random steps: levels uniform in [-amplitude, amplitude], held 0.2 to 1 s.
std::vector<double> random_steps(std::size_t n, double amplitude, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> level(-amplitude, amplitude), hold(0.2, 1.0);
  std::vector<double> u(n);
  std::size_t i = 0;
  while (i < n) {
    const double v = level(rng);
    const std::size_t len = static_cast<std::size_t>(hold(rng) / kTs);
    for (std::size_t j = 0; j < len && i < n; ++j) u[i++] = v;
  }
  return u;
}

/// Independent reference: integrates eq. (5) with 100 substeps per sample (exact exponential per
/// substep, the ZOH input delayed by `delay` read at the substep midpoint), samples at kTs and
/// adds white measurement noise.
std::vector<double> respond(const std::vector<double>& u, double k, double tau, double delay,
                            double noise, std::uint64_t seed) {
  constexpr int kSub = 100;
  const double h = kTs / kSub;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> y(u.size());
  double x = 0.0;
  for (std::size_t n = 0; n < u.size(); ++n) {
    y[n] = x + noise * normal(rng);
    for (int s = 0; s < kSub; ++s) {
      const double t = (static_cast<double>(n) + (s + 0.5) / kSub) * kTs - delay;
      const long idx = std::max(0L, static_cast<long>(std::floor(t / kTs)));
      const double ud = u[static_cast<std::size_t>(idx)];
      x = k * ud + (x - k * ud) * std::exp(-h / tau);
    }
  }
  return y;
}

bool has_warning(const AxisFit& f, SysidWarningKind kind) {
  for (const auto& w : f.warnings) {
    if (w.kind == kind) return true;
  }
  return false;
}

TEST(SimulateFirstOrder, MatchesTheContinuousStepResponseWithFractionalDelay) {
  const double k = 0.9, tau = 0.18, d = 0.025;
  std::vector<double> u(200, 0.0);
  for (std::size_t i = 10; i < u.size(); ++i) u[i] = 0.2;
  const std::vector<double> y = simulate_first_order(u, kTs, k, tau, d, 0.0);
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double t = static_cast<double>(i) * kTs - 10 * kTs - d;
    const double expected = t > 0.0 ? 0.2 * k * (1.0 - std::exp(-t / tau)) : 0.0;
    EXPECT_NEAR(y[i], expected, 1e-12) << "sample " << i;
  }
  // The initial state decays with tau when the input is zero.
  const std::vector<double> free =
      simulate_first_order(std::vector<double>(50, 0.0), kTs, k, tau, 0.0, 0.1);
  EXPECT_NEAR(free[40], 0.1 * std::exp(-0.4 / tau), 1e-12);
}

TEST(NrmseFit, PerfectMeanAndConstantCases) {
  const std::vector<double> y = {1.0, 2.0, 3.0, 4.0};
  EXPECT_DOUBLE_EQ(nrmse_fit_percent(y, y), 100.0);
  EXPECT_NEAR(nrmse_fit_percent(y, {2.5, 2.5, 2.5, 2.5}), 0.0, 1e-12);
  EXPECT_LT(nrmse_fit_percent(y, {4.0, 3.0, 2.0, 1.0}), 0.0);
  EXPECT_EQ(nrmse_fit_percent({1.0, 1.0}, {1.0, 1.0}), 100.0);
}

struct Case {
  double k, tau;
};

TEST(FitFirstOrder, RecoversGainAndTimeConstantWithin2PercentUnderNoise) {
  // Table 2's roll and pitch values, 30 s at 100 Hz, 0.1 rad steps, 0.2 deg noise.
  for (const Case c : {Case{0.91, 0.1901}, Case{0.96, 0.1721}, Case{1.2, 0.05}}) {
    const std::vector<double> u = random_steps(3000, 0.1, 7);
    const std::vector<double> y = respond(u, c.k, c.tau, 0.0, 0.0035, 11);
    const AxisFit f = fit_first_order_axis(u, y, kTs, SysidSettings{}, "roll");
    EXPECT_NEAR(f.gain, c.k, 0.02 * c.k);
    EXPECT_NEAR(f.time_constant_s, c.tau, 0.02 * c.tau);
    EXPECT_EQ(f.delay_s, 0.0);
    EXPECT_GT(f.fit_percent, 90.0);
    EXPECT_TRUE(f.warnings.empty()) << f.warnings.front().message;
    // Bounds: finite, positive and small for this much data.
    EXPECT_GT(f.gain_ci95, 0.0);
    EXPECT_LT(f.gain_ci95, 0.02 * c.k);
    EXPECT_GT(f.time_constant_ci95_s, 0.0);
    EXPECT_LT(f.time_constant_ci95_s, 0.02 * c.tau);
    EXPECT_NEAR(f.rmse_rad, 0.0035, 0.0007);
    ASSERT_EQ(f.model_response_rad.size(), y.size());
  }
}

TEST(FitFirstOrder, OutputErrorBeatsBiasedArxUnderHeavyNoise) {
  // With noise on y the ARX regressor y[n] is noisy (errors in variables): a is biased low, so
  // tau comes out short. The output-error fit must still recover the truth.
  const std::vector<double> u = random_steps(4000, 0.1, 3);
  const std::vector<double> y = respond(u, 0.91, 0.19, 0.0, 0.01, 5);
  const AxisFit f = fit_first_order_axis(u, y, kTs, SysidSettings{}, "roll");
  EXPECT_NEAR(f.time_constant_s, 0.19, 0.02 * 0.19);
  EXPECT_NEAR(f.gain, 0.91, 0.02 * 0.91);
  EXPECT_GT(std::abs(f.arx_time_constant_s - 0.19), std::abs(f.time_constant_s - 0.19));
}

TEST(FitFirstOrder, RecoversIntegerAndFractionalDelays) {
  SysidSettings s;
  s.fit_delay = true;
  s.max_delay_s = 0.1;
  for (double d : {0.03, 0.025, 0.0}) {
    const std::vector<double> u = random_steps(3000, 0.1, 21);
    const std::vector<double> y = respond(u, 0.93, 0.18, d, 0.0035, 23);
    const AxisFit f = fit_first_order_axis(u, y, kTs, s, "pitch");
    EXPECT_NEAR(f.delay_s, d, 0.002) << "delay " << d;
    EXPECT_NEAR(f.gain, 0.93, 0.02 * 0.93) << "delay " << d;
    EXPECT_NEAR(f.time_constant_s, 0.18, 0.02 * 0.18) << "delay " << d;
    EXPECT_GT(f.delay_ci95_s, 0.0);
    EXPECT_LT(f.delay_ci95_s, 0.005);
    EXPECT_GT(f.fit_percent, 90.0);
  }
  // Fitting no delay to a delayed system: worse fit and a longer apparent time constant.
  const std::vector<double> u = random_steps(3000, 0.1, 21);
  const std::vector<double> y = respond(u, 0.93, 0.18, 0.05, 0.0035, 23);
  const AxisFit without = fit_first_order_axis(u, y, kTs, SysidSettings{}, "pitch");
  const AxisFit with = fit_first_order_axis(u, y, kTs, s, "pitch");
  EXPECT_GT(with.fit_percent, without.fit_percent);
  EXPECT_GT(without.time_constant_s, 0.2);
  EXPECT_NEAR(with.delay_s, 0.05, 0.002);
}

TEST(FitFirstOrder, ConstantCommandRaisesTheWarning) {
  const std::vector<double> u(2000, 0.0);
  const std::vector<double> y = respond(u, 0.9, 0.2, 0.0, 0.0035, 1);
  const AxisFit f = fit_first_order_axis(u, y, kTs, SysidSettings{}, "roll");
  EXPECT_TRUE(has_warning(f, SysidWarningKind::kConstantCommand));
  EXPECT_THAT(f.warnings.front().message, ::testing::HasSubstr("roll: command nearly constant"));
  // A constant non-zero command (a trim) is just as uninformative.
  const std::vector<double> trim(2000, 0.05);
  const AxisFit g =
      fit_first_order_axis(trim, respond(trim, 0.9, 0.2, 0.0, 0.0035, 2), kTs, {}, "pitch");
  EXPECT_TRUE(has_warning(g, SysidWarningKind::kConstantCommand));
  // With a zero command k has no effect on the response at all: J^T J is singular.
  EXPECT_TRUE(has_warning(f, SysidWarningKind::kIllConditioned));
  EXPECT_TRUE(std::isinf(f.gain_ci95));
}

TEST(FitFirstOrder, SmallExcitationAgainstNoiseAndShortLogsWarn) {
  const std::vector<double> u = random_steps(3000, 0.02, 4);
  const AxisFit f = fit_first_order_axis(u, respond(u, 0.9, 0.2, 0.0, 0.01, 6), kTs, {}, "roll");
  EXPECT_TRUE(has_warning(f, SysidWarningKind::kLowSignalToNoise));
  EXPECT_FALSE(has_warning(f, SysidWarningKind::kConstantCommand));

  const std::vector<double> v = random_steps(150, 0.1, 4);
  const AxisFit g = fit_first_order_axis(v, respond(v, 0.9, 0.2, 0.0, 0.0035, 6), kTs, {}, "roll");
  EXPECT_TRUE(has_warning(g, SysidWarningKind::kTooFewSamples));
  EXPECT_TRUE(has_warning(g, SysidWarningKind::kShortLog));
}

TEST(FitFirstOrder, RejectsBadArguments) {
  const std::vector<double> u(100, 0.0);
  EXPECT_THROW(fit_first_order_axis(u, std::vector<double>(99, 0.0), kTs, {}), ConfigError);
  EXPECT_THROW(fit_first_order_axis(u, u, 0.0, {}), ConfigError);
  std::vector<double> bad = u;
  bad[5] = std::nan("");
  EXPECT_THROW(fit_first_order_axis(u, bad, kTs, {}), ConfigError);
  SysidSettings s;
  s.max_delay_s = -0.1;
  try {
    fit_first_order_axis(u, u, kTs, s);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("max_delay_s"));
  }
}

/// A log of both axes with different models (roll excited first, then pitch).
AttitudeLog two_axis_log() {
  AttitudeLog log;
  log.source = "synthetic";
  const std::vector<double> ur = random_steps(3000, 0.1, 31), up = random_steps(3000, 0.1, 32);
  log.roll_cmd_rad = ur;
  log.pitch_cmd_rad = up;
  log.roll_rad = respond(ur, 0.91, 0.1901, 0.0, 0.0035, 33);
  log.pitch_rad = respond(up, 0.96, 0.1721, 0.0, 0.0035, 34);
  for (std::size_t i = 0; i < ur.size(); ++i) log.time_s.push_back(1.0 + kTs * i);
  return log;
}

TEST(IdentifyAttitudeModel, FitsBothAxesOfALog) {
  const AttitudeIdentification id = identify_attitude_model(two_axis_log());
  EXPECT_NEAR(id.sample_time_s, kTs, 1e-12);
  EXPECT_EQ(id.time_s.size(), 3000u);
  EXPECT_NEAR(id.roll.time_constant_s, 0.1901, 0.02 * 0.1901);
  EXPECT_NEAR(id.pitch.time_constant_s, 0.1721, 0.02 * 0.1721);
  EXPECT_NEAR(id.roll.gain, 0.91, 0.02 * 0.91);
  EXPECT_NEAR(id.pitch.gain, 0.96, 0.02 * 0.96);
  EXPECT_FALSE(id.has_warnings());
  const AttitudeLoopModel m = id.attitude_model();
  EXPECT_EQ(m.roll_time_constant_s, id.roll.time_constant_s);
  EXPECT_EQ(m.pitch_gain, id.pitch.gain);
}

TEST(IdentifyAttitudeModel, ResamplesAJitteredLog) {
  // Time stamps with +-20 % jitter around 10 ms: the log is interpolated onto a 10 ms grid.
  AttitudeLog log = two_axis_log();
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> jitter(-0.002, 0.002);
  for (std::size_t i = 1; i + 1 < log.time_s.size(); ++i) log.time_s[i] += jitter(rng);
  const AttitudeIdentification id = identify_attitude_model(log);
  EXPECT_NEAR(id.sample_time_s, kTs, 0.0015);
  EXPECT_NEAR(id.roll.time_constant_s, 0.1901, 0.05 * 0.1901);
  EXPECT_NEAR(id.pitch.gain, 0.96, 0.05 * 0.96);
}

TEST(IdentifyAttitudeModel, SnippetLoadsAsTheVehicleFilesAttitudeModel) {
  const AttitudeIdentification id = identify_attitude_model(two_axis_log());
  const std::string snippet = attitude_model_yaml(id);
  EXPECT_THAT(snippet, ::testing::HasSubstr("attitude_model:"));
  std::ifstream f(std::string(MAVMPC_SOURCE_DIR) + "/config/vehicles/neo.yaml");
  ASSERT_TRUE(f.good());
  std::stringstream ss;
  ss << f.rdbuf();
  std::string text = ss.str();
  // Replace the section: from "attitude_model:" to the next top-level key.
  const std::size_t begin = text.find("\nattitude_model:");
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = text.find("\nlimits:", begin);
  ASSERT_NE(end, std::string::npos);
  text = text.substr(0, begin + 1) + snippet + "\n" + text.substr(end + 1);
  EXPECT_EQ(text.find("0.1901"), std::string::npos);  // the old values are gone
  const VehicleParams v = parse_vehicle_yaml(text, "neo.yaml+snippet");
  EXPECT_NEAR(v.attitude_model.roll_time_constant_s, id.roll.time_constant_s,
              1e-5 * id.roll.time_constant_s);
  EXPECT_NEAR(v.attitude_model.pitch_time_constant_s, id.pitch.time_constant_s,
              1e-5 * id.pitch.time_constant_s);
  EXPECT_NEAR(v.attitude_model.roll_gain, id.roll.gain, 1e-5 * id.roll.gain);
  EXPECT_NEAR(v.attitude_model.pitch_gain, id.pitch.gain, 1e-5 * id.pitch.gain);
  EXPECT_EQ(v.mass_kg, 3.42);  // the rest of the file is untouched
}

TEST(IdentifyAttitudeModel, JsonHoldsValuesBoundsAndWarnings) {
  AttitudeLog log = two_axis_log();
  std::fill(log.pitch_cmd_rad.begin(), log.pitch_cmd_rad.end(), 0.0);
  const AttitudeIdentification id = identify_attitude_model(log);
  const nlohmann::json j = nlohmann::json::parse(sysid_json(id));
  EXPECT_EQ(j.at("source"), "synthetic");
  EXPECT_NEAR(j.at("roll").at("time_constant_s").get<double>(), id.roll.time_constant_s, 1e-12);
  EXPECT_GT(j.at("roll").at("fit_percent").get<double>(), 90.0);
  EXPECT_TRUE(j.at("roll").at("warnings").empty());
  EXPECT_TRUE(j.at("has_warnings").get<bool>());
  bool constant = false;
  for (const auto& w : j.at("pitch").at("warnings")) {
    constant = constant || w.at("kind") == "constant_command";
  }
  EXPECT_TRUE(constant);
}

}  // namespace
}  // namespace mavmpc
