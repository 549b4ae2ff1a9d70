#include "mavmpc/core/config_error.hpp"

#include <cmath>
#include <sstream>

#include "mavmpc/core/types.hpp"

namespace mavmpc {

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool lo_ok = min_inclusive ? v >= min : v > min;
  const bool hi_ok = max_inclusive ? v <= max : v < max;
  return lo_ok && hi_ok;
}

std::string Range::describe() const {
  const bool has_lo = min > -1e299;
  const bool has_hi = max < 1e299;
  std::ostringstream s;
  if (has_lo && has_hi) {
    s << "in " << (min_inclusive ? "[" : "(") << format_number(min) << ", " << format_number(max)
      << (max_inclusive ? "]" : ")");
  } else if (has_lo) {
    s << (min_inclusive ? ">= " : "> ") << format_number(min);
  } else if (has_hi) {
    s << (max_inclusive ? "<= " : "< ") << format_number(max);
  } else {
    s << "a finite number";
  }
  return s.str();
}

std::string format_number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

void require_in_range(const std::string& where, const std::string& field, double value,
                      const Range& range) {
  if (range.contains(value)) return;
  throw ConfigError(where + ": '" + field + "' = " + format_number(value) + ": must be " +
                    range.describe());
}

void require_angle_in_range_deg(const std::string& where, const std::string& field_deg,
                                double angle_rad, const Range& range_deg) {
  require_in_range(where, field_deg, angle_rad * 180.0 / kPi, range_deg);
}

}  // namespace mavmpc
