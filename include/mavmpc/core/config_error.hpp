#pragma once
/// \file The one exception type mavmpc throws, and only while setting up.

#include <stdexcept>
#include <string>

namespace mavmpc {

/// Bad configuration or input file: the message names the source (file and line where known),
/// the key, the offending value and what is allowed.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& message) : std::runtime_error(message) {}
};

/// Inclusive or exclusive numeric bounds used to validate settings.
struct Range {
  double min = -1e300;
  double max = 1e300;
  bool min_inclusive = true;
  bool max_inclusive = true;

  static Range positive() { return {0.0, 1e300, false, true}; }
  static Range non_negative() { return {0.0, 1e300, true, true}; }
  static Range closed(double lo, double hi) { return {lo, hi, true, true}; }
  static Range open_closed(double lo, double hi) { return {lo, hi, false, true}; }
  static Range any() { return {}; }

  bool contains(double v) const;
  /// Human-readable form, e.g. "> 0" or "in [-90, 90]".
  std::string describe() const;
};

/// Throws ConfigError "<where>: '<field>' = <value>: must be <range>" unless range contains value
/// (and value is finite).
void require_in_range(const std::string& where, const std::string& field, double value,
                      const Range& range);

/// require_in_range for each entry of a vector (Vec3, Eigen::Vector2d, ...), naming it
/// "<field>[i]".
template <class Vector>
void require_each_in_range(const std::string& where, const std::string& field, const Vector& values,
                           const Range& range) {
  for (int i = 0; i < static_cast<int>(values.size()); ++i) {
    require_in_range(where, field + "[" + std::to_string(i) + "]", values(i), range);
  }
}

/// require_in_range for an angle held in radians and given in degrees (field "<name>_deg"):
/// the message and the range are in degrees.
void require_angle_in_range_deg(const std::string& where, const std::string& field_deg,
                                double angle_rad, const Range& range_deg);

/// Formats a double compactly and exactly enough to be recognised in a message.
std::string format_number(double v);

}  // namespace mavmpc
