#include "mavmpc/sim/wind.hpp"

#include <cmath>

#include "mavmpc/core/config_error.hpp"

namespace mavmpc {

void Gust::validate(const std::string& where, const std::string& key) const {
  require_in_range(where, key + "start_s", start_s, Range::closed(0.0, 1e6));
  require_in_range(where, key + "duration_s", duration_s, Range::open_closed(0.0, 1e6));
  require_each_in_range(where, key + "velocity_mps", velocity_mps, Range::closed(-100.0, 100.0));
}

void WindSettings::validate(const std::string& where) const {
  require_each_in_range(where, "mean_mps", mean_mps, Range::closed(-100.0, 100.0));
  require_in_range(where, "turbulence_intensity_mps", turbulence_intensity_mps,
                   Range::closed(0.0, 50.0));
  require_in_range(where, "turbulence_correlation_time_s", turbulence_correlation_time_s,
                   Range::open_closed(0.0, 1e4));
  for (std::size_t g = 0; g < gusts.size(); ++g) {
    gusts[g].validate(where, "gusts[" + std::to_string(g) + "].");
  }
}

WindModel::WindModel(const WindSettings& settings, std::uint64_t seed) : settings_(settings) {
  settings_.validate();
  reset(seed);
}

void WindModel::reset(std::uint64_t seed, double start_time_s) {
  rng_.seed(seed);
  normal_.reset();
  time_s_ = start_time_s;
  const double sigma = settings_.turbulence_intensity_mps;
  for (int i = 0; i < 3; ++i) turbulence_(i) = sigma > 0.0 ? sigma * normal_(rng_) : 0.0;
}

void WindModel::advance(double dt_s) {
  time_s_ += dt_s;
  const double sigma = settings_.turbulence_intensity_mps;
  if (!(sigma > 0.0) || !(dt_s > 0.0)) return;
  if (dt_s != cached_dt_s_) {
    cached_dt_s_ = dt_s;
    cached_a_ = std::exp(-dt_s / settings_.turbulence_correlation_time_s);
    cached_b_ = sigma * std::sqrt(1.0 - cached_a_ * cached_a_);
  }
  for (int i = 0; i < 3; ++i) {
    turbulence_(i) = cached_a_ * turbulence_(i) + cached_b_ * normal_(rng_);
  }
}

Vec3 WindModel::gust_velocity(double time_s) const {
  Vec3 v = Vec3::Zero();
  for (const Gust& g : settings_.gusts) {
    const double s = (time_s - g.start_s) / g.duration_s;
    if (s < 0.0 || s > 1.0) continue;
    v += 0.5 * (1.0 - std::cos(2.0 * kPi * s)) * g.velocity_mps;  // 1 - cos gust
  }
  return v;
}

}  // namespace mavmpc
