#pragma once
/// \file A scenario: one closed-loop experiment (vehicle, trajectory, wind, sensor, controller
/// settings, duration, seed), loaded from a YAML file under config/scenarios/.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "mavmpc/control/land_detector.hpp"
#include "mavmpc/control/lmpc.hpp"
#include "mavmpc/control/nmpc.hpp"
#include "mavmpc/control/pid_controller.hpp"
#include "mavmpc/control/reference_governor.hpp"
#include "mavmpc/control/stale_state_watchdog.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/estimation/disturbance_observer.hpp"
#include "mavmpc/estimation/force_engagement.hpp"
#include "mavmpc/estimation/state_predictor.hpp"
#include "mavmpc/experiment/faults.hpp"
#include "mavmpc/model/vehicle_params.hpp"
#include "mavmpc/sim/odometry_sensor.hpp"
#include "mavmpc/sim/sim_settings.hpp"
#include "mavmpc/sim/wind.hpp"
#include "mavmpc/trajectory/trajectory.hpp"

namespace mavmpc {

/// When a run counts as crashed (it is then stopped and reported, never a hang).
struct SafetyLimits {
  double max_position_error_m = 10.0;  ///< distance from the reference [m]
  double max_tilt_rad = 1.4;           ///< angle of body z from world z [rad] (80 deg: flipped)
  /// Optional floor: the vehicle crashes below this height, or on a touchdown at or below it
  /// outside a take-off or landing (the simulated ground stops it from sinking further) [m]
  /// (`safety.min_altitude_m`). The ground itself is `simulation: ground:`.
  std::optional<double> min_altitude_m;
  /// Sinking more than this below the lowest height the reference has asked for so far ends the
  /// run as failed, with the reason (`safety.max_altitude_loss_m`) [m]: a vehicle that cannot
  /// hold its height (e.g. too heavy for its rotors) must not be reported as flying.
  double max_altitude_loss_m = 1.0;
  /// Being more than this below the lowest height the reference has asked for (once the vehicle
  /// has reached it) is an event: the run could not follow its reference, whatever the
  /// controller (`safety.max_sink_m`) [m], in (0, 100]. Odometry noise and the paper's
  /// manoeuvres stay within centimetres; a vehicle near its thrust limit sinks decimetres.
  double max_sink_m = 0.2;

  void validate(const std::string& where) const;
};

/// What a step scenario measures: the response of one axis to a set-point step.
struct StepSpec {
  int axis = 0;              ///< 0 = x, 1 = y, 2 = z
  double step_time_s = 0.0;  ///< when the set point jumps [s]
  double from_m = 0.0;       ///< set point before the step [m]
  double to_m = 1.0;         ///< set point after the step [m]
};

/// Where a run starts (YAML `initial_state:`); every field is optional. Unset, the runner starts at
/// rest in hover at the reference's start point (on the ground if the trajectory takes off).
struct InitialState {
  std::optional<Vec3> position_m;    ///< world [m] (`position_m`; default: the reference's start)
  std::optional<Vec3> velocity_mps;  ///< world [m/s] (`velocity_mps`; default zero)
  /// ZYX Euler angles (`attitude_deg: [roll, pitch, yaw]`; default level at the reference yaw).
  std::optional<EulerAngles> attitude;
  /// At rest on the ground below position_m, rotors idle (`on_ground`); then velocity and a
  /// tilted attitude are errors.
  bool on_ground = false;

  /// Throws ConfigError "<where>: '<field>' ..." on a position beyond 1e5 m, a speed beyond
  /// 100 m/s, a roll or yaw beyond 180 deg, a pitch of 90 deg or more, or, on the ground, a
  /// velocity or a tilt. (Whether the ground is there is Scenario::validate()'s.)
  void validate(const std::string& where = "initial_state") const;
};

/// Most control ticks (duration_s x control_rate_hz) a scenario may have: each is logged, so a run
/// of 1e6 ticks (2.8 h at 100 Hz) already needs several hundred MB.
constexpr double kMaxScenarioControlTicks = 1e6;

/// The largest `seed` a scenario (or `mavmpc run --seed`) may give; seeds are in [0, this].
constexpr long long kMaxScenarioSeed = 2147483647;
/// What `duration_s` (and `mavmpc run --duration`) may be [s]; it must also be at least one
/// control tick and at most kMaxScenarioControlTicks ticks (Scenario::validate).
inline Range scenario_duration_range() { return Range::open_closed(0.0, 1e6); }

struct Scenario {
  std::string name;         ///< file stem unless `name:` is given
  std::string description;  ///< one line for reports
  std::string source;       ///< file it came from ("<string>" when parsed from text)
  /// The YAML text it was parsed from and the folder its relative paths resolve against: what a
  /// copy in another process (Python's pickle) parses again before it sets the changed fields.
  std::string yaml_text;
  std::string base_dir;
  VehicleParams vehicle;  ///< the airframe (plant and controllers)
  std::shared_ptr<const Trajectory> trajectory;
  SimSettings sim = default_scenario_sim();  ///< with the ground on (simulation.ground.enabled)
  WindSettings wind;
  OdometrySettings sensor;
  double duration_s = 10.0;        ///< simulated time [s]
  std::uint64_t seed = 1;          ///< seeds wind and sensor noise
  double control_rate_hz = 100.0;  ///< outer-loop rate [Hz]; must divide the simulation rate
  double metrics_start_s = 0.0;    ///< RMSE and max error are taken over [start, duration]
  /// Whether the controllers see the future reference over their horizon (a trajectory) or only
  /// the current set point held over the horizon (a set-point change, as in the paper's step
  /// experiment, where the step is not known before it happens). YAML `reference_preview`.
  bool reference_preview = true;
  SafetyLimits safety;
  std::optional<InitialState> initial_state;  ///< `initial_state:`; unset: see InitialState
  /// Delay compensation for every controller (`predictor:`, estimation/state_predictor.hpp).
  StatePredictorSettings predictor;
  /// The ramp that blends the observer's F_ext in at engagement (`observer.engagement_ramp_s`).
  ForceEngagementSettings engagement;
  /// Touchdown detection during a landing (`landing_detector:`).
  LandDetectorSettings land_detector;
  std::optional<StepSpec> step;  ///< set for step trajectories (step metrics are reported)
  PidSettings pid;
  LinearMpcSettings lmpc;
  /// The NMPC's horizon and weights are the linear MPC's (identical costs, as in the paper);
  /// `controller: nmpc:` sets the NMPC's own method settings and may override single weights
  /// (q_position, q_velocity, q_attitude, r_command, r_delta_command) for the NMPC only.
  NonlinearMpcSettings nmpc;
  /// The disturbance observer (§6) gives the controllers F_ext; off, they get zero.
  bool observer_enabled = true;
  DisturbanceObserverSettings observer;
  IntegralActionSettings integral_action;  ///< optional, off by default
  /// A constant force applied directly to the plant, world frame [N] (`disturbance: force_n`).
  Vec3 external_force_n = Vec3::Zero();
  /// Every controller runs behind a stale-state watchdog (`controller.stale_state_timeout_s`).
  /// The per-tick time budget is `controller.deadline_us` (in lmpc and nmpc settings).
  StaleStateWatchdogSettings watchdog;
  /// Every controller sees the reference through a governor (`controller.reference_governor`).
  ReferenceGovernorSettings reference_governor;
  /// Injected faults (`faults:`); the sensor latency and jitter, the fault gusts and the
  /// reference jump are already folded into sensor, wind and trajectory when the file is loaded.
  FaultSettings faults;

  /// Throws ConfigError naming the field, value and rule (also for more than
  /// kMaxScenarioControlTicks control ticks).
  void validate() const;
};

/// Loads a scenario file; relative paths inside it (vehicle, CSV trajectory) are relative to
/// the file's folder. Unknown keys are errors. Throws ConfigError naming file, line and key.
Scenario load_scenario_file(const std::string& path);
/// Same from text; base_dir resolves relative paths.
Scenario parse_scenario_yaml(const std::string& text, const std::string& source,
                             const std::string& base_dir);

}  // namespace mavmpc
