#pragma once
// Private: what the two autopilot-log readers share once they have their series: attitude series
// in mavmpc's frames, the spans of flight (modes, arming), the choice of one segment and its
// sampling into an AttitudeLog.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/core/types.hpp"
#include "mavmpc/sysid/autopilot_log.hpp"

namespace mavmpc::detail {

/// Roll and pitch (FLU, rad) at increasing times [s].
struct AngleSeries {
  std::vector<double> time_s, roll_rad, pitch_rad;
  std::size_t size() const { return time_s.size(); }
  /// For a command: a record at the same time as the last one replaces it (the later set-point
  /// is the one the controller used; ArduPilot may log two GUIA in one loop).
  void drop_last_if_at(double t_s) {
    if (!time_s.empty() && time_s.back() == t_s) {
      time_s.pop_back();
      roll_rad.pop_back();
      pitch_rad.pop_back();
    }
  }
  /// Appends an attitude given as an NED/FRD quaternion (w, x, y, z), converted to FLU roll and
  /// pitch through mavlink/ned_frames. Returns false (appending nothing) if q is not finite or
  /// far from unit norm (an autopilot's "no set-point" zero quaternion).
  bool push_ned_frd_quaternion(double t_s, double w, double x, double y, double z);
  /// Appends an attitude given as NED/FRD ZYX Euler angles [rad].
  void push_ned_frd_euler(double t_s, double roll_rad, double pitch_rad, double yaw_rad);
};

/// A logged state number (a mode, an arming state) as an int; -1 if it is not a whole number in
/// [0, 65535] (a crafted file may store it as a float of any value).
inline int state_number(double v) {
  return v >= 0.0 && v <= 65535.0 && v == static_cast<double>(static_cast<int>(v))
             ? static_cast<int>(v)
             : -1;
}

/// A scalar at increasing times [s].
struct ScalarSeries {
  std::vector<double> time_s, value;
};

/// A span of the flight in one state (a mode, armed or not), as a candidate segment.
struct FlightSpan {
  double start_s = 0.0;
  double end_s = 0.0;
  bool preferred = false;  ///< the mode meant for identification (GUIDED_NOGPS, OFFBOARD)
  std::string label;       ///< e.g. "mode 20 (GUIDED_NOGPS)"
};

/// Largest standard deviation of the command's roll and pitch samples in [a, b] [rad].
double command_variation_rad(const AngleSeries& command, double a, double b);

/// The segment to identify from: the window if given (clipped to the response's span), else the
/// longest preferred span whose command (command_for(span)) varies by at least 0.5 degrees
/// (SysidSettings' constant-command threshold), else the longest such span. Throws ConfigError
/// naming the source and the spans if none varies.
struct ChosenSegment {
  double start_s = 0.0;
  double end_s = 0.0;
  std::string reason;
};
ChosenSegment choose_segment(const std::vector<FlightSpan>& spans,
                             const std::function<const AngleSeries&(double, double)>& command_for,
                             const AngleSeries& response, const FlightLogWindow& window,
                             const std::string& source);

/// The response's samples in [a, b] from the first command on, each with the last command at or
/// before it (zero-order hold). Throws ConfigError naming the source, the segment and the
/// signal if fewer than kMinAttitudeLogSamples remain.
AttitudeLog sample_segment(const AngleSeries& command, const AngleSeries& response, double a,
                           double b, const std::string& source, const std::string& what);

/// Number of samples of series in [a, b].
std::size_t samples_in(const std::vector<double>& time_s, double a, double b);

/// Median of the values with time in [a, b], or nothing.
std::optional<double> median_in(const ScalarSeries& series, double a, double b);

/// Time stamps of a series must increase strictly: throws ConfigError "<where()>: ..." otherwise
/// (where() is called only then).
template <class Where>
void require_increasing_time(const std::vector<double>& time_s, double t_s, Where&& where) {
  if (!time_s.empty() && !(t_s > time_s.back())) {
    throw ConfigError(where() + ": time " + format_number(t_s) + " s is not after the previous " +
                      format_number(time_s.back()) + " s");
  }
}

}  // namespace mavmpc::detail
