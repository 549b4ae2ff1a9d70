#pragma once
/// \file A scenario: one closed-loop experiment (vehicle, trajectory, wind, sensor, controller
/// settings, duration, seed), loaded from a YAML file under config/scenarios/.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/experiment/faults.hpp"
#include "mavmpc/flight/flight_plan.hpp"
#include "mavmpc/sim/odometry_sensor.hpp"
#include "mavmpc/sim/sim_settings.hpp"
#include "mavmpc/sim/wind.hpp"

namespace mavmpc {

/// Most control ticks (duration_s x control_rate_hz) a scenario may have: each is logged, so a run
/// of 1e6 ticks (2.8 h at 100 Hz) already needs several hundred MB.
constexpr double kMaxScenarioControlTicks = 1e6;

/// The largest `seed` a scenario (or `mavmpc run --seed`) may give; seeds are in [0, this].
constexpr long long kMaxScenarioSeed = 2147483647;
/// What `duration_s` (and `mavmpc run --duration`) may be [s]; it must also be at least one
/// control tick and at most kMaxScenarioControlTicks ticks (Scenario::validate).
inline Range scenario_duration_range() { return Range::open_closed(0.0, 1e6); }

/// A flight plan (flight/flight_plan.hpp: vehicle, reference, controller and observer settings)
/// in a simulated world: plant, wind, sensor, seed, a direct force and faults.
struct Scenario : FlightPlan {
  /// The YAML text it was parsed from and the folder its relative paths resolve against: what a
  /// copy in another process (Python's pickle) parses again before it sets the changed fields.
  std::string yaml_text;
  std::string base_dir;
  SimSettings sim = default_scenario_sim();  ///< with the ground on (simulation.ground.enabled)
  WindSettings wind;
  OdometrySettings sensor;
  std::uint64_t seed = 1;  ///< seeds wind and sensor noise
  /// A constant force applied directly to the plant, world frame [N] (`disturbance: force_n`).
  Vec3 external_force_n = Vec3::Zero();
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

/// `scenario` flown with the realism profile (docs/simulator.md, "Realism profile"): every model
/// on with its defaults, and a Gauss-Markov turbulence replaced by the cited Dryden turbulence at
/// the mean wind's horizontal speed (W20) and 1 m altitude, as the profile's calibration flew it.
/// A turbulence without a horizontal mean wind of 0.5 m/s or more (Dryden needs one) stays. What
/// `mavmpc compare --realism` flies; validated (throws ConfigError naming the scenario).
Scenario with_realism_profile(Scenario scenario);

}  // namespace mavmpc
