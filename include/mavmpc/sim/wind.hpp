#pragma once
/// \file Wind: constant mean, first-order Gauss-Markov turbulence per axis (exactly discretised),
/// and scripted 1-cos gusts. The plant samples it once per integration step and holds it over the
/// RK4 step; it acts through the air-relative velocity v_rel = v - v_wind (eq. 3b).

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "mavmpc/core/types.hpp"

namespace mavmpc {

/// One scripted gust: v(t) = velocity/2 (1 - cos(2 pi (t - start)/duration)) on
/// [start, start + duration], zero elsewhere; it peaks at `velocity_mps` at mid-duration.
struct Gust {
  double start_s = 0.0;              ///< onset time [s], >= 0
  double duration_s = 1.0;           ///< length [s], > 0
  Vec3 velocity_mps = Vec3::Zero();  ///< peak gust velocity, world frame [m/s]

  /// Throws ConfigError "<where>: '<key>start_s' ..." on a bad value; key is the gust's path
  /// ("gusts[2].") in the settings that hold it.
  void validate(const std::string& where, const std::string& key = "") const;
};

/// Wind settings (defaults: calm air).
struct WindSettings {
  Vec3 mean_mps = Vec3::Zero();  ///< constant mean wind, world frame [m/s] (`mean_mps`)
  /// Turbulence standard deviation per axis [m/s], >= 0; 0 disables turbulence
  /// (`turbulence_intensity_mps`).
  double turbulence_intensity_mps = 0.0;
  /// Gauss-Markov correlation time [s], > 0 (`turbulence_correlation_time_s`); a Dryden length
  /// scale L at mean airspeed V corresponds to L / V.
  double turbulence_correlation_time_s = 1.0;
  std::vector<Gust> gusts;  ///< scripted gusts, added to mean and turbulence (`gusts`)

  /// Throws ConfigError naming the field, value and allowed range.
  void validate(const std::string& where = "wind") const;
};

/// Wind generator. Deterministic for a given seed; allocation-free after construction.
class WindModel {
 public:
  /// Validates settings (throws ConfigError). The turbulence starts in its stationary
  /// distribution (a draw with standard deviation sigma per axis).
  WindModel(const WindSettings& settings, std::uint64_t seed);

  /// Restarts the clock at start_time_s with the generator reseeded.
  void reset(std::uint64_t seed, double start_time_s = 0.0);
  /// Advances the turbulence and the clock by dt_s (exact discretisation
  /// x+ = a x + sigma sqrt(1 - a^2) w, a = exp(-dt / T_c), so the statistics do not depend on
  /// the step). Never throws or allocates.
  void advance(double dt_s);
  /// Wind velocity at the current time, world frame [m/s].
  Vec3 velocity() const { return settings_.mean_mps + turbulence_ + gust_velocity(time_s_); }
  /// Sum of the scripted gusts at time t [m/s].
  Vec3 gust_velocity(double time_s) const;
  /// Current turbulence component [m/s].
  const Vec3& turbulence() const { return turbulence_; }
  double time_s() const { return time_s_; }
  const WindSettings& settings() const { return settings_; }

 private:
  WindSettings settings_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  Vec3 turbulence_ = Vec3::Zero();
  double time_s_ = 0.0;
  double cached_dt_s_ = -1.0;
  double cached_a_ = 0.0;
  double cached_b_ = 0.0;
};

}  // namespace mavmpc
