#pragma once
/// \file A flight log of the attitude loop (commanded and measured roll and pitch) and its CSV
/// loader: the input of the identification of paper §3.2.

#include <cstddef>
#include <string>
#include <vector>

namespace mavmpc {

/// Time series of the attitude loop, SI units, one entry per sample. Angles are body-frame ZYX
/// Euler angles [rad].
struct AttitudeLog {
  std::string source = "<memory>";         ///< file name (or description) for messages
  std::vector<double> time_s;              ///< sample times [s], strictly increasing
  std::vector<double> roll_cmd_rad;        ///< phi_cmd [rad]
  std::vector<double> roll_rad;            ///< measured phi [rad]
  std::vector<double> pitch_cmd_rad;       ///< theta_cmd [rad]
  std::vector<double> pitch_rad;           ///< measured theta [rad]
  std::vector<double> yaw_rate_cmd_radps;  ///< optional psi_dot_cmd [rad/s]; empty if absent
  std::vector<double> thrust_n;            ///< optional commanded thrust [N]; empty if absent

  std::size_t size() const { return time_s.size(); }
  /// Throws ConfigError (naming source) unless the required series have equal length (the
  /// optional ones that length or empty), at least kMinAttitudeLogSamples samples, every value is
  /// finite and time increases strictly.
  void validate() const;
};

/// Fewest samples a log may have to be loaded at all (the fit warns well above this).
constexpr std::size_t kMinAttitudeLogSamples = 20;

/// Column names of a log CSV. A column whose name ends in `_deg` (angles) or `_deg_s` (yaw
/// rate) is read in degrees (resp. deg/s) and converted; all others are SI. Optional columns
/// that are empty strings, or absent from the file, are skipped.
struct AttitudeLogColumns {
  std::string time = "t";                     ///< time [s]
  std::string roll_cmd = "roll_cmd";          ///< commanded roll
  std::string roll = "roll";                  ///< measured roll
  std::string pitch_cmd = "pitch_cmd";        ///< commanded pitch
  std::string pitch = "pitch";                ///< measured pitch
  std::string yaw_rate_cmd = "yaw_rate_cmd";  ///< optional commanded yaw rate
  std::string thrust = "thrust_cmd";          ///< optional commanded thrust [N]
};

/// Parses CSV text: optional `#` comment lines and blank lines, then a header row naming the
/// columns (comma separated, surrounding spaces ignored, extra columns allowed), then one row of
/// numbers per sample. Throws ConfigError "<source>:<line>: <problem>" for a missing required
/// column, a duplicated column, a row with the wrong number of cells, a non-numeric cell, a NaN
/// or infinite value, time that does not increase strictly, or fewer than kMinAttitudeLogSamples
/// rows.
AttitudeLog parse_attitude_log_csv(const std::string& text, const std::string& source,
                                   const AttitudeLogColumns& columns = AttitudeLogColumns{});

/// Reads the file and parses it as above (source = path). Throws ConfigError if unreadable.
AttitudeLog load_attitude_log_csv(const std::string& path,
                                  const AttitudeLogColumns& columns = AttitudeLogColumns{});

}  // namespace mavmpc
