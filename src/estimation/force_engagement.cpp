#include "mavmpc/estimation/force_engagement.hpp"

#include <algorithm>
#include <cmath>

#include "mavmpc/core/config_error.hpp"

namespace mavmpc {

void ForceEngagementSettings::validate(const std::string& where) const {
  require_in_range(where, "engagement_ramp_s", ramp_s, Range::closed(0.0, 10.0));
}

ForceEngagementRamp::ForceEngagementRamp(const ForceEngagementSettings& settings)
    : settings_(settings) {
  settings_.validate();
}

double ForceEngagementRamp::weight() const noexcept {
  if (!(settings_.ramp_s > 0.0)) return 1.0;
  const double s = std::clamp(elapsed_s_ / settings_.ramp_s, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);  // smoothstep: no jump in the force or its rate
}

Vec3 ForceEngagementRamp::apply(const Vec3& force_n, double dt_s) noexcept {
  const double w = weight();
  if (std::isfinite(dt_s) && dt_s > 0.0) elapsed_s_ += dt_s;
  return w == 1.0 ? force_n : Vec3(w * force_n);
}

}  // namespace mavmpc
