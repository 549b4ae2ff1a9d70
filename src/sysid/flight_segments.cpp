#include "sysid/flight_segments.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mavmpc/mavlink/ned_frames.hpp"
#include "mavmpc/sysid/attitude_sysid.hpp"

namespace mavmpc::detail {
namespace {

void push_flu(AngleSeries& s, double t_s, const Quat& q_ned_frd) {
  const EulerAngles e = euler_from_quaternion(mavlink::enu_flu_from_ned_frd(q_ned_frd));
  s.time_s.push_back(t_s);
  s.roll_rad.push_back(e.roll_rad);
  s.pitch_rad.push_back(e.pitch_rad);
}

std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

double std_in(const std::vector<double>& t, const std::vector<double>& v, double a, double b) {
  double sum = 0.0, sum2 = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < a || t[i] > b) continue;
    sum += v[i];
    sum2 += v[i] * v[i];
    ++n;
  }
  if (n < 2) return 0.0;
  const double mean = sum / static_cast<double>(n);
  return std::sqrt(std::max(0.0, sum2 / static_cast<double>(n) - mean * mean));
}

}  // namespace

bool AngleSeries::push_ned_frd_quaternion(double t_s, double w, double x, double y, double z) {
  const double norm = std::sqrt(w * w + x * x + y * y + z * z);
  if (!std::isfinite(norm) || std::abs(norm - 1.0) > 0.01) return false;
  push_flu(*this, t_s, Quat(w / norm, x / norm, y / norm, z / norm));
  return true;
}

void AngleSeries::push_ned_frd_euler(double t_s, double roll_rad, double pitch_rad,
                                     double yaw_rad) {
  push_flu(*this, t_s, quaternion_from_euler({roll_rad, pitch_rad, yaw_rad}));
}

double command_variation_rad(const AngleSeries& command, double a, double b) {
  return std::max(std_in(command.time_s, command.roll_rad, a, b),
                  std_in(command.time_s, command.pitch_rad, a, b));
}

std::size_t samples_in(const std::vector<double>& time_s, double a, double b) {
  return static_cast<std::size_t>(
      std::count_if(time_s.begin(), time_s.end(), [&](double t) { return t >= a && t <= b; }));
}

ChosenSegment choose_segment(const std::vector<FlightSpan>& spans,
                             const std::function<const AngleSeries&(double, double)>& command_for,
                             const AngleSeries& response, const FlightLogWindow& window,
                             const std::string& source) {
  if (response.size() == 0) throw ConfigError(source + ": the log has no attitude sample");
  const double first = response.time_s.front(), last = response.time_s.back();
  if (window.given()) {
    ChosenSegment s{window.from_s.value_or(first), window.to_s.value_or(last), "--from/--to"};
    if (s.start_s > last || s.end_s < first) {
      throw ConfigError(source + ": --from/--to [" + format_number(s.start_s) + ", " +
                        format_number(s.end_s) + "] s is outside the log's attitude samples [" +
                        format_number(first) + ", " + format_number(last) + "] s");
    }
    return s;
  }
  const double threshold = SysidSettings{}.min_command_std_rad;
  const FlightSpan* best = nullptr;
  std::string seen;
  for (const FlightSpan& span : spans) {
    const double a = std::max(span.start_s, first), b = std::min(span.end_s, last);
    if (!(b > a)) continue;
    const double variation = command_variation_rad(command_for(a, b), a, b);
    seen += (seen.empty() ? "" : "; ") + span.label + " [" + short_number(a) + ", " +
            short_number(b) + "] s: command std " + short_number(variation * 180.0 / kPi) + " deg";
    if (variation < threshold) continue;
    const auto length = [&](const FlightSpan* s) {
      return std::min(s->end_s, last) - std::max(s->start_s, first);
    };
    if (best == nullptr || (span.preferred && !best->preferred) ||
        (span.preferred == best->preferred && length(&span) > length(best))) {
      best = &span;
    }
  }
  if (best == nullptr) {
    throw ConfigError(source + ": no flight segment where the attitude command varies by " +
                      format_number(threshold * 180.0 / kPi) + " deg or more (" +
                      (seen.empty() ? std::string("no span of flight") : seen) +
                      "); give --from/--to");
  }
  return {std::max(best->start_s, first), std::min(best->end_s, last), best->label};
}

AttitudeLog sample_segment(const AngleSeries& command, const AngleSeries& response, double a,
                           double b, const std::string& source, const std::string& what) {
  AttitudeLog log;
  log.source = source;
  std::size_t k = 0;
  for (std::size_t i = 0; i < response.size(); ++i) {
    const double t = response.time_s[i];
    if (t < a || t > b) continue;
    while (k + 1 < command.size() && command.time_s[k + 1] <= t) ++k;
    if (command.size() == 0 || command.time_s[k] > t) continue;  // before the first command
    log.time_s.push_back(t);
    log.roll_cmd_rad.push_back(command.roll_rad[k]);
    log.pitch_cmd_rad.push_back(command.pitch_rad[k]);
    log.roll_rad.push_back(response.roll_rad[i]);
    log.pitch_rad.push_back(response.pitch_rad[i]);
  }
  if (log.size() < kMinAttitudeLogSamples) {
    throw ConfigError(source + ": the segment [" + format_number(a) + ", " + format_number(b) +
                      "] s has " + std::to_string(log.size()) + " samples of " + what +
                      ", need at least " + std::to_string(kMinAttitudeLogSamples));
  }
  return log;
}

std::optional<double> median_in(const ScalarSeries& series, double a, double b) {
  std::vector<double> v;
  for (std::size_t i = 0; i < series.time_s.size(); ++i) {
    if (series.time_s[i] >= a && series.time_s[i] <= b) v.push_back(series.value[i]);
  }
  if (v.empty()) return std::nullopt;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace mavmpc::detail
