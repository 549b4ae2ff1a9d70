#pragma once
/// \file Fault injection for closed-loop runs: the `faults:` section of a scenario file (odometry
/// dropouts, latency, jitter and outliers; a wrong model in the controllers; gusts; loss of a
/// rotor; a jumping reference), what the runner does with it, and how a run is judged
/// (survived / degraded / crashed, recovery time). docs/faults.md describes every fault.

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "mavmpc/core/enum_names.hpp"
#include "mavmpc/core/setting_fields.hpp"
#include "mavmpc/core/types.hpp"
#include "mavmpc/model/vehicle_params.hpp"
#include "mavmpc/sim/wind.hpp"
#include "mavmpc/trajectory/trajectory.hpp"

namespace mavmpc {

/// No odometry at all in [start_s, start_s + duration_s).
struct OdometryGap {
  double start_s = 0.0;
  double duration_s = 0.5;

  /// The fields, declared once (mavmpc/core/setting_fields.hpp); keys of an `odometry.gaps`
  /// entry, each required.
  static auto fields() {
    using S = OdometryGap;
    return std::make_tuple(
        setting("start_s", &S::start_s, "s", Range::closed(0.0, 1e6), "the gap starts here"),
        setting("duration_s", &S::duration_s, "s", Range::open_closed(0.0, 1e4),
                "and lasts this long"));
  }
};

/// The first odometry message delivered at or after time_s has offset_m added to its position.
struct OdometryOutlier {
  double time_s = 0.0;
  Vec3 offset_m = Vec3(1.0, 0, 0);

  /// Keys of an `odometry.outliers` entry, each required.
  static auto fields() {
    using S = OdometryOutlier;
    return std::make_tuple(setting("time_s", &S::time_s, "s", Range::closed(0.0, 1e6),
                                   "the first message at or after this time is offset"),
                           setting("offset_m", &S::offset_m, "m", Range::closed(-1e3, 1e3),
                                   "by this, in the world frame"));
  }
};

/// Rotor rotor_index stops producing thrust at time_s; the vehicle's autopilot re-solves its
/// allocation over the remaining rotors detection_delay_s later.
struct RotorFailure {
  double time_s = 0.0;
  int rotor_index = 0;
  double detection_delay_s = 0.0;

  /// Keys of `rotor_failure:`, required but detection_delay_s. The rotor's upper bound is the
  /// vehicle's (FaultSettings::validate()).
  static auto fields() {
    using S = RotorFailure;
    return std::make_tuple(
        setting("time_s", &S::time_s, "s", Range::closed(0.0, 1e6), "the rotor stops here"),
        setting("rotor", &S::rotor_index, "", Range::non_negative(),
                "0-based, counter-clockwise from the front (the vehicle file's order), below "
                "the vehicle's rotor count")
            .named("rotor_index"),
        setting("detection_delay_s", &S::detection_delay_s, "s", Range::closed(0.0, 10.0),
                "the autopilot re-solves its allocation this much later")
            .with(kSettingOptionalKey));
  }
};

/// From time_s on the reference is shifted by offset_m (an unannounced set-point jump).
struct ReferenceJump {
  double time_s = 0.0;
  Vec3 offset_m = Vec3(20.0, 0, 0);

  /// Keys of `reference_jump:`, each required.
  static auto fields() {
    using S = ReferenceJump;
    return std::make_tuple(
        setting("time_s", &S::time_s, "s", Range::closed(0.0, 1e6), "the reference jumps here"),
        setting("offset_m", &S::offset_m, "m", Range::closed(-1e3, 1e3),
                "by this, in the world frame"));
  }
};

/// How a faulty run is judged; see assess_fault_run().
struct FaultAssessment {
  double max_error_m = 0.5;
  double recovery_band_m = 0.1;
  /// Unset: the end of the last timed fault (gap end, outlier, gust end, rotor failure, jump),
  /// or 0 when the faults are all permanent.
  std::optional<double> recovery_from_s;

  /// Keys of `assessment:`.
  static auto fields() {
    using S = FaultAssessment;
    return std::make_tuple(
        setting("max_error_m", &S::max_error_m, "m", Range::open_closed(0.0, 1e4),
                "survived needs the largest error over the metrics window at most this"),
        setting("recovery_band_m", &S::recovery_band_m, "m", Range::open_closed(0.0, 1e4),
                "recovered once the error stays within this band until the end"),
        setting("recovery_from_s", &S::recovery_from_s, "s", Range::closed(0.0, 1e6),
                "recovery time is counted from here (none: the end of the last timed fault)"));
  }
};

/// Outcome of a run under faults.
enum class FaultOutcome { kSurvived, kDegraded, kCrashed };
const char* to_string(FaultOutcome o);
/// The words of the fault files' `outcomes:` and `outcome:`, and of to_string.
inline constexpr EnumName<FaultOutcome> kFaultOutcomeNames[] = {
    {FaultOutcome::kSurvived, "survived"},
    {FaultOutcome::kDegraded, "degraded"},
    {FaultOutcome::kCrashed, "crashed"}};

/// A known deviation from the expected behaviour, kept visible in the campaign's table instead of
/// being hidden by a relaxed expectation (`expect.known_issues`).
struct KnownFaultIssue {
  std::string controller;                         ///< pid, lmpc, nmpc
  FaultOutcome outcome = FaultOutcome::kCrashed;  ///< the outcome it shows instead
  std::string note;                               ///< what happens and why
};

/// The `faults:` section. Every field defaults to "no fault".
struct FaultSettings {
  // Odometry (`faults.odometry`).
  double drop_probability = 0.0;
  std::vector<OdometryGap> gaps;  ///< windows without any message
  double extra_latency_s = 0.0;
  double latency_jitter_s = 0.0;
  std::vector<OdometryOutlier> outliers;  ///< position spikes
  // The controllers' and the observer's model (`faults.model`); the plant keeps the vehicle file.
  double model_mass_scale = 1.0;
  double model_time_constant_scale = 1.0;
  double model_gain_scale = 1.0;
  // Plant faults.
  std::optional<RotorFailure> rotor_failure;  ///< `faults.rotor_failure`
  // Reference faults.
  std::optional<ReferenceJump> reference_jump;  ///< `faults.reference_jump`
  // (Gusts, `faults.gusts`, are added to the scenario's wind settings when it is loaded.)
  double last_gust_end_s = 0.0;  ///< end of the last fault gust [s] (for the recovery clock)

  FaultAssessment assessment;
  /// Outcomes this scenario is expected to end with for every controller (`expect.outcomes`).
  std::vector<FaultOutcome> expected_outcomes = {FaultOutcome::kSurvived, FaultOutcome::kDegraded};
  /// Run events that must occur (`expect.events`): controller statuses by name ("stale_state",
  /// "deadline", "invalid_input", ...) or "odometry_outlier" (rejected by the observer).
  std::vector<std::string> expected_events;
  /// Known deviations (see KnownFaultIssue).
  std::vector<KnownFaultIssue> known_issues;

  /// True when the section asked for anything at all.
  bool any() const;
  /// Start of the recovery clock [s] (see FaultAssessment::recovery_from_s).
  double recovery_from_s() const;
  /// Throws ConfigError naming the field, the value and the allowed range.
  void validate(const std::string& where, int rotor_count) const;

  /// The numbers of `odometry:` and of `model:`, declared once (mavmpc/core/setting_fields.hpp).
  static auto odometry_fields();
  static auto model_fields();
};

inline auto FaultSettings::odometry_fields() {
  using S = FaultSettings;
  return std::make_tuple(
      setting("drop_probability", &S::drop_probability, "", Range{0.0, 1.0, true, false},
              "each message is lost with this probability"),
      setting("extra_latency_s", &S::extra_latency_s, "s", Range::closed(0.0, 1.0),
              "added to sensor.latency_s (the total at most 1 s)"),
      setting("latency_jitter_s", &S::latency_jitter_s, "s", Range::closed(0.0, 1.0),
              "sets sensor.latency_jitter_s: each message's latency + U(0, jitter)"));
}

inline auto FaultSettings::model_fields() {
  using S = FaultSettings;
  return std::make_tuple(
      setting("mass_scale", &S::model_mass_scale, "", Range::closed(0.5, 2.0),
              "believed mass / true mass")
          .named("model_mass_scale"),
      setting("time_constant_scale", &S::model_time_constant_scale, "", Range::closed(0.5, 2.0),
              "believed tau_phi, tau_theta of eq. (5) / true")
          .named("model_time_constant_scale"),
      setting("gain_scale", &S::model_gain_scale, "", Range::closed(0.5, 2.0),
              "believed k_phi, k_theta of eq. (5) / true")
          .named("model_gain_scale"));
}

/// The vehicle the controllers and the observer believe in: the plant's with the model faults.
VehicleParams model_vehicle(const VehicleParams& plant, const FaultSettings& faults);

/// The reference with the jump applied (the base itself when there is none).
std::shared_ptr<const Trajectory> with_reference_fault(std::shared_ptr<const Trajectory> base,
                                                       const FaultSettings& faults);

/// Decides the fate of each odometry message (dropped, delivered, delivered with an offset).
/// Deterministic for a seed.
class OdometryFaultInjector {
 public:
  OdometryFaultInjector(const FaultSettings& faults, std::uint64_t seed);
  /// Message delivered at now_s; returns false if it is lost, else may add an outlier offset.
  bool deliver(double now_s, VehicleState* message);
  int dropped() const { return dropped_; }

 private:
  FaultSettings faults_;
  std::vector<bool> outlier_done_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  int dropped_ = 0;
};

}  // namespace mavmpc
