#include "experiment/settings_docs.hpp"

#include "mavmpc/control/land_detector.hpp"
#include "mavmpc/control/lmpc.hpp"
#include "mavmpc/control/nmpc.hpp"
#include "mavmpc/control/pid_controller.hpp"
#include "mavmpc/control/reference_governor.hpp"
#include "mavmpc/control/stale_state_watchdog.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/core/setting_fields.hpp"
#include "mavmpc/estimation/disturbance_observer.hpp"
#include "mavmpc/estimation/force_engagement.hpp"
#include "mavmpc/estimation/state_predictor.hpp"
#include "mavmpc/experiment/faults.hpp"
#include "mavmpc/flight/flight_plan.hpp"
#include "mavmpc/model/vehicle_params.hpp"
#include "mavmpc/sim/odometry_sensor.hpp"
#include "mavmpc/sim/realism.hpp"
#include "mavmpc/sim/sim_settings.hpp"
#include "mavmpc/sim/wind.hpp"
#include "mavmpc/trajectory/mission_trajectory.hpp"

namespace mavmpc {
namespace {

constexpr const char* kHeader =
    "| key | default | unit | allowed | meaning |\n|---|---|---|---|---|\n";
constexpr const char* kBegin = "<!-- settings:";
constexpr const char* kEnd = "<!-- /settings -->";

// One row per field of the table the filter takes, its key after key_prefix (a sub-section's
// "vibration: "), its default that of `defaults`.
template <class S, class Fields>
std::string rows_of(const S& defaults, const Fields& fields, FieldFilter filter = {},
                    const std::string& key_prefix = "") {
  std::string out;
  for_each_field(fields, [&](const auto& f) {
    if (!filter.takes(f.flags)) return;
    const std::string unit = *f.unit ? std::string(" ") + f.unit + " " : " ";
    out += "| `" + key_prefix + f.key + "` | " + field_text(defaults, f) + " |" + unit + "| " +
           field_allowed(f) + " | " + f.doc + " |\n";
  });
  return out;
}

// The rows of a vehicle-file section, whose keys are required but those flagged optional:
// "required" in place of a default.
template <class S, class Fields>
std::string required_rows(const Fields& fields) {
  const S defaults{};
  std::string out;
  for_each_field(fields, [&](const auto& f) {
    const std::string unit = *f.unit ? std::string(" ") + f.unit + " " : " ";
    const std::string value = f.has(kSettingOptionalKey) ? field_text(defaults, f) : "required";
    out += "| `" + std::string(f.key) + "` | " + value + " |" + unit + "| " + field_allowed(f) +
           " | " + f.doc + " |\n";
  });
  return out;
}

// rows_of a default-constructed S.
template <class S, class Fields>
std::string rows(const Fields& fields, FieldFilter filter = {}) {
  return rows_of(S{}, fields, filter);
}

constexpr FieldFilter kInSection{0, kSettingControllerKey};

}  // namespace

std::vector<std::string> settings_table_names() {
  return {"lmpc",
          "nmpc",
          "pid",
          "observer",
          "observer.integral",
          "predictor",
          "safety",
          "reference_governor",
          "controller",
          "simulation",
          "simulation.ground",
          "wind",
          "wind.gusts",
          "sensor",
          "realism",
          "takeoff",
          "land",
          "landing_detector",
          "faults.odometry",
          "faults.odometry.gaps",
          "faults.odometry.outliers",
          "faults.model",
          "faults.rotor_failure",
          "faults.reference_jump",
          "faults.assessment",
          "vehicle",
          "vehicle.attitude_model",
          "vehicle.limits",
          "vehicle.attitude_controller",
          "vehicle.mavlink"};
}

std::string settings_table(const std::string& name) {
  std::string t = kHeader;
  if (name == "lmpc") {
    t += rows<LinearMpcSettings>(LinearMpcSettings::fields(), kInSection);
  } else if (name == "nmpc") {
    t += rows<NonlinearMpcSettings>(MpcCostSettings::fields(), {kSettingPerController, 0});
    t += rows<NonlinearMpcSettings>(NonlinearMpcSettings::method_fields(), kInSection);
  } else if (name == "pid") {
    t += rows<PidSettings>(PidSettings::fields());
  } else if (name == "observer") {
    t += rows<DisturbanceObserverSettings>(DisturbanceObserverSettings::fields());
    t += rows<ForceEngagementSettings>(ForceEngagementSettings::fields());
  } else if (name == "observer.integral") {
    t += rows<IntegralActionSettings>(IntegralActionSettings::fields());
  } else if (name == "predictor") {
    t += rows<StatePredictorSettings>(StatePredictorSettings::fields());
  } else if (name == "safety") {
    t += rows<SafetyLimits>(SafetyLimits::fields());
  } else if (name == "reference_governor") {
    t += rows<ReferenceGovernorSettings>(ReferenceGovernorSettings::fields());
  } else if (name == "controller") {
    t += rows<LinearMpcSettings>(LinearMpcSettings::fields(), {kSettingControllerKey, 0});
    t += rows<StaleStateWatchdogSettings>(StaleStateWatchdogSettings::fields());
  } else if (name == "simulation") {
    t += rows_of(default_scenario_sim(), SimSettings::fields());
  } else if (name == "simulation.ground") {
    t += rows_of(default_scenario_sim().ground, GroundSettings::fields());
  } else if (name == "wind") {
    t += rows<WindSettings>(WindSettings::fields());
  } else if (name == "wind.gusts") {
    t += rows<Gust>(Gust::fields());
  } else if (name == "sensor") {
    t += rows<OdometrySettings>(OdometrySettings::fields());
  } else if (name == "realism") {
    const RealismSettings r;
    t += rows_of(r, RealismSettings::fields());
    t += rows_of(r.estimator_error, EstimatorErrorSettings::fields(), {}, "estimator_error: ");
    t += rows_of(r.vibration, VibrationSettings::fields(), {}, "vibration: ");
    t += rows_of(r.motor_noise, MotorNoiseSettings::fields(), {}, "motor_noise: ");
  } else if (name == "takeoff") {
    t += rows<TakeoffSettings>(TakeoffSettings::fields());
  } else if (name == "land") {
    t += rows<LandingSettings>(LandingSettings::fields());
  } else if (name == "landing_detector") {
    t += rows<LandDetectorSettings>(LandDetectorSettings::fields());
  } else if (name == "faults.odometry") {
    t += rows<FaultSettings>(FaultSettings::odometry_fields());
  } else if (name == "faults.odometry.gaps") {
    t += required_rows<OdometryGap>(OdometryGap::fields());
  } else if (name == "faults.odometry.outliers") {
    t += required_rows<OdometryOutlier>(OdometryOutlier::fields());
  } else if (name == "faults.model") {
    t += rows<FaultSettings>(FaultSettings::model_fields());
  } else if (name == "faults.rotor_failure") {
    t += required_rows<RotorFailure>(RotorFailure::fields());
  } else if (name == "faults.reference_jump") {
    t += required_rows<ReferenceJump>(ReferenceJump::fields());
  } else if (name == "faults.assessment") {
    t += rows<FaultAssessment>(FaultAssessment::fields());
  } else if (name == "vehicle") {
    t += required_rows<VehicleParams>(VehicleParams::fields());
  } else if (name == "vehicle.attitude_model") {
    t += required_rows<AttitudeLoopModel>(AttitudeLoopModel::fields());
  } else if (name == "vehicle.limits") {
    t += required_rows<CommandLimits>(CommandLimits::fields());
  } else if (name == "vehicle.attitude_controller") {
    t += required_rows<AttitudeControllerGains>(AttitudeControllerGains::fields());
  } else if (name == "vehicle.mavlink") {
    t += required_rows<ThrottleMapSettings>(ThrottleMapSettings::fields());
  } else {
    std::string allowed;
    for (const std::string& n : settings_table_names())
      allowed += (allowed.empty() ? "" : ", ") + n;
    throw ConfigError("unknown settings table '" + name + "'; allowed: " + allowed);
  }
  return t;
}

std::string with_settings_tables(const std::string& text) {
  std::string out;
  std::size_t at = 0;
  for (;;) {
    const std::size_t begin = text.find(kBegin, at);
    if (begin == std::string::npos) break;
    const std::size_t name_end = text.find(" -->\n", begin);
    const std::size_t end = text.find(kEnd, begin);
    if (name_end == std::string::npos || end == std::string::npos || end < name_end) {
      throw ConfigError("a '" + std::string(kBegin) + "' marker without its '" + kEnd + "'");
    }
    const std::size_t name_at = begin + std::string(kBegin).size();
    const std::string name = text.substr(name_at, name_end - name_at);
    out += text.substr(at, name_end + 5 - at) + settings_table(name);
    at = end;
  }
  return out + text.substr(at);
}

}  // namespace mavmpc
