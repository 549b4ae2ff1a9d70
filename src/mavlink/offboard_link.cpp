#include "mavmpc/mavlink/offboard_link.hpp"

#include <algorithm>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "mavmpc/mavlink/conversions.hpp"

namespace mavmpc::mavlink {

SessionEvents::SessionEvents(std::function<void(const std::string&)> on_event)
    : on_event_(std::move(on_event)),
      start_(std::chrono::steady_clock::now()),
      lines_(kMaxLines + 1) {
  for (std::string& line : lines_) line.reserve(kLineChars);
}

double SessionEvents::now_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::int64_t SessionEvents::now_ns() const {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() -
                                                              start_)
      .count();
}

void SessionEvents::add(const char* text) {
  char line[kLineChars + 1];
  const int n = std::snprintf(line, sizeof line, "[%8.3f s] %s", now_s(), text);
  std::string& slot = lines_[std::min(kept_, kMaxLines)];
  slot.assign(line, std::min(static_cast<std::size_t>(std::max(n, 0)), kLineChars));
  if (kept_ < kMaxLines) {
    ++kept_;
  } else {
    ++dropped_;
  }
  if (on_event_) on_event_(slot);
}

void SessionEvents::addf(const char* format, ...) {
  char text[kLineChars + 1];
  va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof text, format, args);
  va_end(args);
  add(text);
}

std::vector<std::string> SessionEvents::lines() const {
  std::vector<std::string> lines(lines_.begin(), lines_.begin() + static_cast<long>(kept_));
  if (dropped_ > 0) {
    lines.push_back("(" + std::to_string(dropped_) + " later events not kept: the log holds " +
                    std::to_string(kMaxLines) + ")");
  }
  return lines;
}

OffboardLink::OffboardLink(MavlinkLink& link, SessionEvents& events, double control_rate_hz)
    : link_(link),
      events_(events),
      control_rate_hz_(control_rate_hz),
      commands_([this](const CommandLong& c) { link_.send(c); },
                [this](const char* e) { events_.add(e); }) {
  ages_ms_.reserve(1 << 20);
}

void OffboardLink::pump(double timeout_s) {
  const auto us = static_cast<std::int64_t>(std::max(0.0, timeout_s) * 1e6);
  link_.poll(us, [this](const Frame& f) { handle(f); });
  for (int i = 0; i < 64 && link_.poll(0, [this](const Frame& f) { handle(f); }) > 0; ++i) {
  }
  housekeeping();
}

void OffboardLink::housekeeping() {
  const double t = events_.now_s();
  if (t >= next_heartbeat_s_) {
    Heartbeat hb;
    hb.type = kMavTypeOnboardController;
    hb.autopilot = kMavAutopilotInvalid;  // not a flight controller
    hb.system_status = kMavStateActive;
    link_.send(hb);
    next_heartbeat_s_ = t + 1.0;
  }
  if (vehicle_.known() && t >= next_timesync_s_) {
    Timesync ts;
    ts.tc1 = 0;
    ts.ts1 = events_.now_ns();
    ts.target_system = vehicle_.system_id();
    ts.target_component = vehicle_.component_id();
    link_.send(ts);
    next_timesync_s_ = t + clock_.request_interval_s();  // faster until the first answer
  }
  commands_.poll(t);
  // ODOMETRY refused, or not here 1 s after we asked: the two older messages instead.
  if (streams_requested_ && !fallback_requested_ && !uses_odometry_) {
    const CommandOutcome o = commands_.outcome(CommandSlot::kStreamOdometry);
    const bool refused = o == CommandOutcome::kRefused || o == CommandOutcome::kUnanswered;
    const bool late = t - commands_.first_sent_s(CommandSlot::kStreamOdometry) > 1.0;
    if (refused || late) {
      fallback_requested_ = true;
      const float us = static_cast<float>(1e6 / control_rate_hz_);
      events_.add("no ODOMETRY: asking for ATTITUDE_QUATERNION + LOCAL_POSITION_NED");
      command(CommandSlot::kStreamAttitude, "stream ATTITUDE_QUATERNION (SET_MESSAGE_INTERVAL)",
              kCmdSetMessageInterval,
              {static_cast<float>(kIdAttitudeQuaternion), us, 0, 0, 0, 0, 0});
      command(CommandSlot::kStreamPosition, "stream LOCAL_POSITION_NED (SET_MESSAGE_INTERVAL)",
              kCmdSetMessageInterval, {static_cast<float>(kIdLocalPositionNed), us, 0, 0, 0, 0, 0});
    }
  }
  for (ParameterRequest& r : parameter_requests_) {
    if (r.answered || r.attempts >= 3 || t - r.last_sent_s < 0.5) continue;
    link_.send(ParameterCheck::request(r.name, vehicle_.system_id(), vehicle_.component_id()));
    ++r.attempts;
    r.last_sent_s = t;
  }
}

void OffboardLink::request_streams() {
  streams_requested_ = true;
  const float us = static_cast<float>(1e6 / control_rate_hz_);
  command(CommandSlot::kStreamOdometry, "stream ODOMETRY (SET_MESSAGE_INTERVAL)",
          kCmdSetMessageInterval, {static_cast<float>(kIdOdometry), us, 0, 0, 0, 0, 0});
  command(CommandSlot::kStreamAttitudeTarget, "stream ATTITUDE_TARGET (SET_MESSAGE_INTERVAL)",
          kCmdSetMessageInterval, {static_cast<float>(kIdAttitudeTarget), 50000, 0, 0, 0, 0, 0});
  command(CommandSlot::kStreamExtendedSysState, "stream EXTENDED_SYS_STATE (SET_MESSAGE_INTERVAL)",
          kCmdSetMessageInterval, {static_cast<float>(kIdExtendedSysState), 200000, 0, 0, 0, 0, 0});
}

void OffboardLink::request_parameters(ParameterCheck* check) {
  parameters_ = check;
  parameter_requests_.clear();
  for (const std::string& n : check->names()) parameter_requests_.push_back({n, 0, -1e9, false});
  housekeeping();
}

bool OffboardLink::parameters_done() const {
  return std::all_of(
      parameter_requests_.begin(), parameter_requests_.end(), [&](const ParameterRequest& r) {
        return r.answered || (r.attempts >= 3 && events_.now_s() - r.last_sent_s >= 0.5);
      });
}

void OffboardLink::command(CommandSlot slot, const char* what, std::uint16_t id,
                           const std::array<float, 7>& params) {
  commands_.set_ids(link_.system_id(), link_.component_id(), vehicle_.system_id(),
                    vehicle_.component_id());
  commands_.start(slot, what, id, params, events_.now_s());
}

void OffboardLink::on_heartbeat(const Frame& f) {
  Heartbeat hb;
  decode(f, &hb);
  const bool first = !vehicle_.known();
  if (!vehicle_.on_heartbeat(f, hb, events_.now_s())) return;
  last_heard_s_ = events_.now_s();
  if (first) {
    // An on-board computer shares its vehicle's system id (component 191).
    link_.set_system_id(f.system_id);
    char text[200];
    std::snprintf(text, sizeof(text),
                  "vehicle heartbeat: system %u component %u, %s (autopilot %u), type %u, on %s; "
                  "attitude set-points: %s",
                  f.system_id, f.component_id, autopilot_name(hb.autopilot).c_str(), hb.autopilot,
                  hb.type, link_.describe().c_str(), to_string(setpoint_style_for(hb.autopilot)));
    events_.add(text);
  }
  if (vehicle_.changed()) {
    events_.addf("vehicle %s, mode %s", vehicle_.armed() ? "armed" : "disarmed",
                 mode_name(vehicle_.autopilot(), vehicle_.mode()).c_str());
  }
}

template <typename Convert>
bool OffboardLink::on_state(std::int64_t vehicle_ns, Convert&& convert) {
  const std::int64_t arrival_ns = events_.now_ns();
  const double t_s = static_cast<double>(clock_.ours(vehicle_ns, arrival_ns)) * 1e-9;
  VehicleState s;
  if (!convert(t_s, &s)) {
    ++unusable_states_;
    return false;
  }
  const double arrival_s = static_cast<double>(arrival_ns) * 1e-9;
  state_ = StateSample{s, arrival_s, true};
  if (ages_ms_.size() < ages_ms_.capacity()) ages_ms_.push_back((arrival_s - t_s) * 1e3);
  return true;
}

void OffboardLink::handle(const Frame& f) {
  if (f.message_id == kIdHeartbeat) return on_heartbeat(f);
  if (!vehicle_.from_vehicle(f)) return;
  last_heard_s_ = events_.now_s();
  switch (f.message_id) {
    case kIdOdometry: {
      Odometry m;
      decode(f, &m);
      // A stamp beyond 2^63 ns (292 years) cannot be a boot time: it saturates (and the clock
      // sync then judges it) instead of overflowing.
      constexpr std::uint64_t kMaxUs = static_cast<std::uint64_t>(INT64_MAX) / 1000;
      const auto ns = static_cast<std::int64_t>(std::min(m.time_usec, kMaxUs)) * 1000;
      // Only a usable ODOMETRY replaces the fallback (an unusable frame, quality -1 or an unknown
      // frame, must not switch LOCAL_POSITION_NED off for good).
      if (on_state(ns, [&](double t, VehicleState* s) { return state_from_odometry(m, t, s); })) {
        uses_odometry_ = true;
      }
      break;
    }
    case kIdAttitudeQuaternion:
      decode(f, &attitude_);
      have_attitude_ = true;
      break;
    case kIdLocalPositionNed: {
      if (uses_odometry_ || !have_attitude_) break;
      LocalPositionNed p;
      decode(f, &p);
      on_state(static_cast<std::int64_t>(p.time_boot_ms) * 1'000'000,
               [&](double t, VehicleState* s) {
                 return state_from_position_attitude(p, attitude_, t, s);
               });
      break;
    }
    case kIdAttitudeTarget: {
      AttitudeTarget m;
      decode(f, &m);
      attitude_target_ = std::make_pair(m, events_.now_s());
      attitude_target_fresh_ = true;
      break;
    }
    case kIdExtendedSysState: {
      ExtendedSysState m;
      decode(f, &m);
      vehicle_.on_extended_sys_state(m);
      break;
    }
    case kIdParamValue: {
      ParamValue m;
      decode(f, &m);
      if (parameters_ != nullptr && parameters_->on_value(m)) {
        const std::string name(m.param_id.data(), strnlen(m.param_id.data(), m.param_id.size()));
        for (ParameterRequest& r : parameter_requests_) {
          if (r.name == name) r.answered = true;
        }
      }
      break;
    }
    case kIdCommandAck: {
      CommandAck ack;
      decode(f, &ack);
      commands_.on_ack(ack, events_.now_s());
      break;
    }
    case kIdTimesync: {
      Timesync ts;
      decode(f, &ts);
      if (ts.tc1 == 0) {
        // The vehicle asks for our clock: answer (PX4 does this to sync with us).
        link_.send(timesync_answer(ts, events_.now_ns(), f.system_id, f.component_id));
      } else if (ts.target_system == 0 || ts.target_system == link_.system_id()) {
        const bool was = clock_.synced();
        clock_.on_answer(ts.ts1, ts.tc1, events_.now_ns());
        if (clock_.synced() && !was) events_.add("clock synchronised (TIMESYNC)");
      }
      break;
    }
    case kIdStatustext: {
      Statustext st;
      decode(f, &st);
      events_.addf("autopilot says (severity %u): %.*s", static_cast<unsigned>(st.severity),
                   static_cast<int>(strnlen(st.text.data(), st.text.size())), st.text.data());
      break;
    }
    default:
      break;
  }
}

}  // namespace mavmpc::mavlink
