// PX4 ULog -> the attitude loop of one segment (declared in sysid/autopilot_log.hpp).
#include <cmath>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/sysid/autopilot_log.hpp"
#include "mavmpc/sysid/ulog_log.hpp"
#include "sysid/flight_segments.hpp"

namespace mavmpc {
namespace {

using detail::AngleSeries;

// PX4's vehicle_status values (msg/VehicleStatus.msg): arming_state ARMED, nav_state OFFBOARD.
constexpr int kArmed = 2;
constexpr int kOffboard = 14;

const UlogFormat* format_of(const UlogLog& log, const UlogSubscription* s) {
  return s ? &log.formats()[s->format] : nullptr;
}

/// A basic field of at least `count` elements, or an error naming the topic and field.
const UlogField& field_of(const UlogLog& log, const UlogFormat& f, const char* name,
                          std::size_t count = 1) {
  const UlogField* field = f.field(name);
  if (field == nullptr || !field->basic || field->count < count) {
    throw ConfigError(log.source() + ": topic " + f.name + " (format at byte " +
                      std::to_string(f.offset) + ") has no field " + name +
                      (count > 1 ? "[" + std::to_string(count) + "]" : std::string()) +
                      " of a basic type");
  }
  return *field;
}

std::string where(const UlogLog& log, const UlogData& d) {
  return log.source() + ": byte " + std::to_string(d.offset()) + ": data of " +
         d.subscription().message_name;
}

/// Reads field[i] of a data message; a message too short for it is an error.
double number(const UlogLog& log, const UlogData& d, const UlogField& f, std::size_t i = 0) {
  if (!d.has(f, i)) throw ConfigError(where(log, d) + ": too short for field " + f.name);
  return d.number(f, i);
}

/// The message's timestamp [s].
double time_of(const UlogLog& log, const UlogData& d, const UlogField& timestamp) {
  if (!d.has(timestamp)) throw ConfigError(where(log, d) + ": too short for its timestamp");
  return static_cast<double>(d.unsigned_integer(timestamp)) * 1e-6;
}

struct QuaternionTopic {
  const UlogSubscription* subscription = nullptr;
  const UlogField* timestamp = nullptr;
  const UlogField* q = nullptr;
  std::size_t skipped = 0;  ///< samples with an invalid (zero or non-unit) quaternion
};

QuaternionTopic quaternion_topic(const UlogLog& log, const char* topic, const char* field) {
  QuaternionTopic t;
  t.subscription = log.find_subscription(topic);
  if (t.subscription == nullptr) {
    throw ConfigError(log.source() + ": the log has no topic " + topic +
                      " (log it: SDLOG_PROFILE default or system identification)");
  }
  const UlogFormat& f = *format_of(log, t.subscription);
  t.timestamp = &field_of(log, f, "timestamp");
  t.q = &field_of(log, f, field, 4);
  return t;
}

void push_quaternion(AngleSeries& s, QuaternionTopic& topic, const UlogLog& log, const UlogData& d,
                     bool command) {
  const double t = time_of(log, d, *topic.timestamp);
  const double w = number(log, d, *topic.q, 0), x = number(log, d, *topic.q, 1),
               y = number(log, d, *topic.q, 2), z = number(log, d, *topic.q, 3);
  if (command) s.drop_last_if_at(t);
  detail::require_increasing_time(s.time_s, t, [&] { return where(log, d); });
  if (!s.push_ned_frd_quaternion(t, w, x, y, z)) ++topic.skipped;
}

std::string skipped_note(const QuaternionTopic& t) {
  return t.skipped == 0 ? std::string()
                        : " (" + std::to_string(t.skipped) +
                              " samples without a unit quaternion "
                              "skipped)";
}

}  // namespace

AutopilotAttitudeLog parse_ulog_attitude_log(std::string bytes, const std::string& source,
                                             const FlightLogWindow& window) {
  const UlogLog log(std::move(bytes), source);
  QuaternionTopic setpoint = quaternion_topic(log, "vehicle_attitude_setpoint", "q_d");
  QuaternionTopic attitude = quaternion_topic(log, "vehicle_attitude", "q");
  const UlogFormat& setpoint_format = *format_of(log, setpoint.subscription);

  // Throttle: vehicle_thrust_setpoint (PX4 1.14 on), else the set-point's thrust_body, else its
  // older scalar thrust; PX4's thrust points along -z of FRD.
  const UlogSubscription* thrust_sub = log.find_subscription("vehicle_thrust_setpoint");
  const UlogField* thrust_time = nullptr;
  const UlogField* thrust_field = nullptr;
  std::size_t thrust_index = 0;
  double thrust_sign = -1.0;
  std::string thrust_signal;
  if (thrust_sub) {
    const UlogFormat& f = *format_of(log, thrust_sub);
    thrust_time = &field_of(log, f, "timestamp");
    thrust_field = &field_of(log, f, "xyz", 3);
    thrust_index = 2;
    thrust_signal = "vehicle_thrust_setpoint.xyz[2]";
  } else if (const UlogField* body = setpoint_format.field("thrust_body");
             body && body->basic && body->count >= 3) {
    thrust_sub = setpoint.subscription;
    thrust_time = setpoint.timestamp;
    thrust_field = body;
    thrust_index = 2;
    thrust_signal = "vehicle_attitude_setpoint.thrust_body[2]";
  } else if (const UlogField* scalar = setpoint_format.field("thrust"); scalar && scalar->basic) {
    thrust_sub = setpoint.subscription;
    thrust_time = setpoint.timestamp;
    thrust_field = scalar;
    thrust_sign = 1.0;
    thrust_signal = "vehicle_attitude_setpoint.thrust";
  }

  const UlogSubscription* status = log.find_subscription("vehicle_status");
  const UlogField* status_time = nullptr;
  const UlogField* nav_state = nullptr;
  const UlogField* arming_state = nullptr;
  if (status) {
    const UlogFormat& f = *format_of(log, status);
    status_time = &field_of(log, f, "timestamp");
    nav_state = &field_of(log, f, "nav_state");
    arming_state = &field_of(log, f, "arming_state");
  }

  AngleSeries command, response;
  detail::ScalarSeries throttle;
  struct Status {
    double t_s;
    int nav_state, arming_state;
  };
  std::vector<Status> states;
  log.for_each_data([&](const UlogData& d) {
    const UlogSubscription* s = &d.subscription();
    if (s == setpoint.subscription) push_quaternion(command, setpoint, log, d, true);
    if (s == attitude.subscription) push_quaternion(response, attitude, log, d, false);
    if (s == thrust_sub) {
      const double t = time_of(log, d, *thrust_time);
      const double u = thrust_sign * number(log, d, *thrust_field, thrust_index);
      if (std::isfinite(u)) {
        throttle.time_s.push_back(t);
        throttle.value.push_back(u);
      }
    }
    if (s == status) {
      const int nav = detail::state_number(number(log, d, *nav_state));
      const int arm = detail::state_number(number(log, d, *arming_state));
      if (states.empty() || states.back().nav_state != nav || states.back().arming_state != arm) {
        states.push_back({time_of(log, d, *status_time), nav, arm});
      }
    }
  });

  std::vector<detail::FlightSpan> spans;
  for (std::size_t i = 0; i < states.size(); ++i) {
    if (states[i].arming_state != kArmed) continue;
    const double end = i + 1 < states.size() ? states[i + 1].t_s : HUGE_VAL;
    spans.push_back({states[i].t_s, end, states[i].nav_state == kOffboard,
                     "armed, nav_state " + std::to_string(states[i].nav_state) +
                         (states[i].nav_state == kOffboard ? " (OFFBOARD)" : "")});
  }
  if (!status) spans.push_back({-HUGE_VAL, HUGE_VAL, false, "the whole log (no vehicle_status)"});
  const auto command_for = [&](double, double) -> const AngleSeries& { return command; };
  const detail::ChosenSegment seg =
      detail::choose_segment(spans, command_for, response, window, source);

  AutopilotAttitudeLog out;
  out.format = FlightLogFormat::kUlog;
  out.command_signal = "vehicle_attitude_setpoint.q_d" + skipped_note(setpoint);
  out.response_signal = "vehicle_attitude.q" + skipped_note(attitude);
  out.attitude =
      detail::sample_segment(command, response, seg.start_s, seg.end_s, source, "vehicle_attitude");
  out.segment_start_s = out.attitude.time_s.front();
  out.segment_end_s = out.attitude.time_s.back();
  out.segment_reason = seg.reason;
  out.throttle.hover_throttle = log.parameter("MPC_THR_HOVER");
  out.throttle.hover_throttle_parameter = "MPC_THR_HOVER";
  out.throttle.thrust_curve_value = log.parameter("THR_MDL_FAC");
  out.throttle.thrust_curve_parameter = "THR_MDL_FAC";
  if (out.throttle.thrust_curve_value && *out.throttle.thrust_curve_value > 0.0) {
    out.throttle.thrust_model_factor = 0.0;
  }
  out.throttle.median_throttle = detail::median_in(throttle, seg.start_s, seg.end_s);
  out.throttle.throttle_signal = thrust_signal;
  return out;
}

}  // namespace mavmpc
