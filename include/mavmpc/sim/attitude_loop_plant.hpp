#pragma once
/// \file Reduced plant: the attitude-loop model of eq. (3a), (3b), (5) (AttitudeLoopDynamics)
/// integrated with RK4 behind the Plant interface, for controller unit tests.

#include <cstdint>

#include "mavmpc/core/types.hpp"
#include "mavmpc/model/attitude_loop_model.hpp"
#include "mavmpc/model/vehicle_params.hpp"
#include "mavmpc/sim/plant.hpp"
#include "mavmpc/sim/sim_settings.hpp"
#include "mavmpc/sim/wind.hpp"

namespace mavmpc {

/// The plant the MPC models: roll and pitch follow first-order responses to their commands
/// (Table 2 parameters from vehicle.attitude_model), yaw follows the yaw-rate command exactly,
/// the thrust command [N] is divided by the mass (mass-normalised T of eq. 3b) after clamping to
/// [0, max rotor thrust], wind acts through the rotor drag (v_rel = v - v_wind), and the external
/// force enters as F_ext / m. Deterministic; step() never allocates or throws.
class AttitudeLoopPlant : public Plant {
 public:
  using Dynamics = AttitudeLoopDynamics;

  /// Throws ConfigError on invalid vehicle, settings or wind. Starts in level hover at the origin.
  AttitudeLoopPlant(const VehicleParams& vehicle, const SimSettings& settings = SimSettings{},
                    const WindSettings& wind = WindSettings{}, std::uint64_t seed = 0);

  /// A non-finite command is ignored (the previous one is held).
  void set_command(const AttitudeCommand& command) override;
  void step() override;
  double step_s() const override { return step_s_; }
  double time_s() const override { return time_s_; }
  /// Position, velocity, attitude from (phi, theta, psi), and body rates from the Euler rates of
  /// eq. (5) through the ZYX kinematics.
  VehicleState state() const override;
  /// Restarts at `initial` (Euler angles from its attitude) with a level hover command
  /// (thrust m g); wind restarted with the construction seed.
  void reset(const VehicleState& initial) override;
  void set_external_force(const Vec3& force_n) override { external_force_n_ = force_n; }

  const Dynamics& dynamics() const { return dynamics_; }
  Vec3 wind_velocity() const override { return wind_.velocity(); }

 private:
  Dynamics dynamics_;
  double mass_kg_;
  double max_thrust_n_;
  std::uint64_t seed_;
  double step_s_;
  WindModel wind_;
  Dynamics::State x_ = Dynamics::State::Zero();
  Dynamics::Input u_ = Dynamics::Input::Zero();
  double yaw_rate_radps_ = 0.0;
  Vec3 external_force_n_ = Vec3::Zero();
  double time_s_ = 0.0;
  double start_time_s_ = 0.0;
  std::int64_t step_count_ = 0;
};

}  // namespace mavmpc
