#include "trajectory/trajectory_ranges.hpp"

#include <cmath>

namespace mavmpc::detail {

void validate_curve_motion(const std::string& where, const std::string& size_key, double size_m,
                           double speed_mps, double ramp_time_s, double duration_s) {
  require_in_range(where, size_key, size_m, Range::open_closed(0.0, 1e4));
  require_in_range(where, "speed_mps", speed_mps, Range::open_closed(0.0, 100.0));
  require_in_range(where, "ramp_time_s", ramp_time_s, Range::closed(0.0, 1e4));
  if (!(std::isinf(duration_s) && duration_s > 0.0)) {  // infinite: the curve runs on
    require_in_range(where, "duration_s", duration_s, Range::open_closed(0.0, 1e6));
  }
  if (!(duration_s >= 2.0 * ramp_time_s)) {
    throw ConfigError(where + ": 'duration_s' = " + format_number(duration_s) +
                      ": must be >= 2 * ramp_time_s = " + format_number(2.0 * ramp_time_s));
  }
}

}  // namespace mavmpc::detail
