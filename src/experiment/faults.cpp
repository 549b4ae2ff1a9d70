#include "mavmpc/experiment/faults.hpp"

#include <algorithm>
#include <cmath>

#include "mavmpc/core/config_error.hpp"

namespace mavmpc {
namespace {

// The base reference, shifted by a constant offset from the jump time on.
class JumpTrajectory final : public Trajectory {
 public:
  JumpTrajectory(std::shared_ptr<const Trajectory> base, const ReferenceJump& jump)
      : base_(std::move(base)), jump_(jump) {}
  ReferencePoint sample(double t) const override {
    ReferencePoint p = base_->sample(t);
    if (t >= jump_.time_s) p.position_m += jump_.offset_m;
    p.time_s = t;
    return p;
  }
  double duration_s() const override { return base_->duration_s(); }
  TrajectoryPhase phase(double t) const override { return base_->phase(t); }

 private:
  std::shared_ptr<const Trajectory> base_;
  ReferenceJump jump_;
};

}  // namespace

const char* to_string(FaultOutcome o) { return enum_name(kFaultOutcomeNames, o); }

bool FaultSettings::any() const {
  return drop_probability > 0.0 || !gaps.empty() || extra_latency_s > 0.0 ||
         latency_jitter_s > 0.0 || !outliers.empty() || model_mass_scale != 1.0 ||
         model_time_constant_scale != 1.0 || model_gain_scale != 1.0 || rotor_failure ||
         reference_jump || last_gust_end_s > 0.0;
}

double FaultSettings::recovery_from_s() const {
  if (assessment.recovery_from_s) return *assessment.recovery_from_s;
  double t = last_gust_end_s;
  for (const OdometryGap& g : gaps) t = std::max(t, g.start_s + g.duration_s);
  for (const OdometryOutlier& o : outliers) t = std::max(t, o.time_s);
  if (rotor_failure) t = std::max(t, rotor_failure->time_s);
  if (reference_jump) t = std::max(t, reference_jump->time_s);
  return t;
}

void FaultSettings::validate(const std::string& where, int rotor_count) const {
  const std::string w = where + ": faults";
  validate_fields(*this, odometry_fields(), w, "odometry.");
  for (std::size_t i = 0; i < gaps.size(); ++i) {
    validate_fields(gaps[i], OdometryGap::fields(), w, "odometry.gaps[" + std::to_string(i) + "].");
  }
  for (std::size_t i = 0; i < outliers.size(); ++i) {
    validate_fields(outliers[i], OdometryOutlier::fields(), w,
                    "odometry.outliers[" + std::to_string(i) + "].");
  }
  validate_fields(*this, model_fields(), w, "model.");
  if (rotor_failure) {
    // The rotor's range is the vehicle's, so it is checked here first.
    require_in_range(w, "rotor_failure.rotor", rotor_failure->rotor_index,
                     Range::closed(0, rotor_count - 1));
    validate_fields(*rotor_failure, RotorFailure::fields(), w, "rotor_failure.");
  }
  if (reference_jump) {
    validate_fields(*reference_jump, ReferenceJump::fields(), w, "reference_jump.");
  }
  validate_fields(assessment, FaultAssessment::fields(), w, "assessment.");
  if (expected_outcomes.empty()) throw ConfigError(w + ": 'expect.outcomes' must not be empty");
}

VehicleParams model_vehicle(const VehicleParams& plant, const FaultSettings& faults) {
  VehicleParams v = plant;
  v.mass_kg *= faults.model_mass_scale;
  v.attitude_model.roll_time_constant_s *= faults.model_time_constant_scale;
  v.attitude_model.pitch_time_constant_s *= faults.model_time_constant_scale;
  v.attitude_model.roll_gain *= faults.model_gain_scale;
  v.attitude_model.pitch_gain *= faults.model_gain_scale;
  return v;
}

std::shared_ptr<const Trajectory> with_reference_fault(std::shared_ptr<const Trajectory> base,
                                                       const FaultSettings& faults) {
  if (!faults.reference_jump || !base) return base;
  return std::make_shared<JumpTrajectory>(std::move(base), *faults.reference_jump);
}

OdometryFaultInjector::OdometryFaultInjector(const FaultSettings& faults, std::uint64_t seed)
    : faults_(faults), outlier_done_(faults.outliers.size(), false), rng_(seed) {}

bool OdometryFaultInjector::deliver(double now_s, VehicleState* message) {
  for (const OdometryGap& g : faults_.gaps) {
    if (now_s >= g.start_s && now_s < g.start_s + g.duration_s) {
      ++dropped_;
      return false;
    }
  }
  // Draw only when asked, so a scenario without random drops keeps its random streams.
  if (faults_.drop_probability > 0.0 && uniform_(rng_) < faults_.drop_probability) {
    ++dropped_;
    return false;
  }
  for (std::size_t i = 0; i < faults_.outliers.size(); ++i) {
    if (!outlier_done_[i] && now_s >= faults_.outliers[i].time_s) {
      message->position_m += faults_.outliers[i].offset_m;
      outlier_done_[i] = true;
    }
  }
  return true;
}

}  // namespace mavmpc
