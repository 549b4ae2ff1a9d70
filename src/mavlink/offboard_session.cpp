#include "mavmpc/mavlink/offboard_session.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/estimation/disturbance_observer.hpp"
#include "mavmpc/experiment/outer_loop.hpp"
#include "mavmpc/experiment/faults.hpp"
#include "mavmpc/mavlink/conversions.hpp"
#include "mavmpc/mavlink/throttle_map.hpp"
#include "mavmpc/model/command_limits.hpp"

namespace mavmpc::mavlink {

void OffboardSettings::validate() const {
  const std::string w = "mavmpc fly";
  require_in_range(w, "--duration", duration_s, {0.0, 86400.0, false, true});
  require_in_range(w, "--heartbeat-timeout", heartbeat_timeout_s, {0.0, 600.0, false, true});
  require_in_range(w, "odometry_timeout_s", odometry_timeout_s, {0.0, 600.0, false, true});
  require_in_range(w, "--link-timeout", link_timeout_s, {0.05, 60.0, true, true});
  require_in_range(w, "--shutdown-hover", shutdown_hover_s, Range::closed(0.0, 10.0));
  require_in_range(w, "stream_before_mode_s", stream_before_mode_s, Range::closed(0.0, 10.0));
}

const char* to_string(OffboardEnd e) {
  switch (e) {
    case OffboardEnd::kDuration: return "duration";
    case OffboardEnd::kInterrupted: return "interrupted";
    case OffboardEnd::kLinkLost: return "link_lost";
    case OffboardEnd::kNoHeartbeat: return "no_heartbeat";
    case OffboardEnd::kNoOdometry: return "no_odometry";
    case OffboardEnd::kCommandRefused: return "command_refused";
    case OffboardEnd::kSafetyLimit: return "safety_limit";
  }
  return "?";
}

namespace {

using Clock = std::chrono::steady_clock;

const char* result_name(std::uint8_t r) {
  switch (r) {
    case kResultAccepted: return "ACCEPTED";
    case kResultTemporarilyRejected: return "TEMPORARILY_REJECTED";
    case kResultDenied: return "DENIED";
    case kResultUnsupported: return "UNSUPPORTED";
    case kResultFailed: return "FAILED";
    default: return "other";
  }
}

double tilt_rad(const VehicleState& s) {
  return std::acos(std::clamp((s.attitude * Vec3::UnitZ()).z(), -1.0, 1.0));
}

/// Vehicle clock -> our clock. A TIMESYNC answer gives the offset to within half its round
/// trip; the answer with the shortest round trip wins (its bound is the tightest), and the bound
/// of the kept one grows slowly so a drifting clock is followed. Before any answer the first
/// message's stamp is taken as "now" (ages are then relative to that message).
class ClockOffset {
 public:
  void on_timesync_answer(std::int64_t ours_sent_ns, std::int64_t theirs_ns, std::int64_t now_ns) {
    const std::int64_t rtt = now_ns - ours_sent_ns;
    if (rtt < 0 || rtt > 1'000'000'000) return;
    best_rtt_ns_ = static_cast<std::int64_t>(static_cast<double>(best_rtt_ns_) * 1.1) + 1000;
    if (!synced_ || rtt <= best_rtt_ns_) {
      offset_ns_ = theirs_ns - (ours_sent_ns + rtt / 2);
      best_rtt_ns_ = rtt;
      synced_ = true;
      have_offset_ = true;
    }
  }
  /// Our time [ns] of a vehicle time stamp [ns].
  std::int64_t ours(std::int64_t theirs_ns, std::int64_t now_ns) {
    if (!have_offset_) {
      offset_ns_ = theirs_ns - now_ns;
      have_offset_ = true;
    }
    return theirs_ns - offset_ns_;
  }
  bool synced() const { return synced_; }

 private:
  std::int64_t offset_ns_ = 0;  // vehicle minus ours
  std::int64_t best_rtt_ns_ = 0;
  bool synced_ = false;
  bool have_offset_ = false;
};

/// A COMMAND_LONG that waits for its COMMAND_ACK, resent up to three times.
struct PendingCommand {
  CommandLong command;
  const char* what = "";
  bool active = false;
  bool accepted = false;
  bool failed = false;
  int attempts = 0;
  double last_sent_s = -1e9;
};

class Session {
 public:
  Session(const Scenario& scenario, Controller& controller, MavlinkLink& link,
          const OffboardSettings& settings, const std::atomic<bool>& stop,
          const std::function<void(const std::string&)>& on_event)
      : scenario_(scenario),
        link_(link),
        settings_(settings),
        stop_(stop),
        on_event_(on_event),
        model_(model_vehicle(scenario.vehicle, scenario.faults)),
        throttle_(*scenario.vehicle.mavlink, model_.hover_thrust_n()),
        loop_(scenario, model_, controller, 1.0 / scenario.control_rate_hz),
        start_(Clock::now()) {
    const double ticks = settings.duration_s * scenario.control_rate_hz;
    const std::size_t capacity = static_cast<std::size_t>(ticks * 1.6) + 1000;
    report_.run.ticks.reserve(capacity);
    ages_ms_.reserve(capacity);
    latencies_us_.reserve(capacity);
    report_.run.controller = controller.name();
    report_.run.scenario = scenario.name;
    report_.run.seed = scenario.seed;
  }

  OffboardReport run() {
    if (wait_for_heartbeat() && wait_for_state()) control_loop();
    finish();
    return std::move(report_);
  }

 private:
  double now_s() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  std::int64_t now_ns() const {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - start_).count();
  }
  /// Time on the reference clock (0 at the first odometry).
  double flight_s() const { return now_s() - t0_s_; }

  void event(const std::string& text) {
    char stamp[32];
    std::snprintf(stamp, sizeof(stamp), "[%8.3f s] ", now_s());
    report_.events.push_back(stamp + text);
    if (on_event_) on_event_(report_.events.back());
  }

  void end(OffboardEnd why, const std::string& detail) {
    if (ended_) return;
    ended_ = true;
    report_.end = why;
    report_.end_detail = detail;
    event("end (" + std::string(to_string(why)) + "): " + detail);
  }

  // --- periodic messages -------------------------------------------------------------------
  void housekeeping() {
    const double t = now_s();
    if (t >= next_heartbeat_s_) {
      Heartbeat hb;
      hb.type = kMavTypeOnboardController;
      hb.autopilot = kMavAutopilotInvalid;  // not a flight controller
      hb.system_status = kMavStateActive;
      link_.send(hb);
      next_heartbeat_s_ = t + 1.0;
    }
    if (vehicle_known_ && t >= next_timesync_s_) {
      Timesync ts;
      ts.tc1 = 0;
      ts.ts1 = now_ns();
      ts.target_system = report_.vehicle_system_id;
      ts.target_component = report_.vehicle_component_id;
      link_.send(ts);
      // Faster at first, so the clock is known before the flight starts.
      next_timesync_s_ = t + (report_.clock_synchronised ? 1.0 : 0.2);
    }
    for (PendingCommand* c : {&interval_odometry_, &interval_attitude_, &interval_position_,
                              &arm_command_, &mode_command_}) {
      resend_if_due(c, t);
    }
  }

  void start_command(PendingCommand* c, const char* what, std::uint16_t id,
                     std::array<float, 7> params) {
    c->command = CommandLong{};
    c->command.command = id;
    c->command.param = params;
    c->command.target_system = report_.vehicle_system_id;
    c->command.target_component = report_.vehicle_component_id;
    c->what = what;
    c->active = true;
    c->accepted = false;
    c->failed = false;
    c->attempts = 0;
    c->last_sent_s = -1e9;
    resend_if_due(c, now_s());
  }

  void resend_if_due(PendingCommand* c, double t) {
    if (!c->active || t - c->last_sent_s < 1.0) return;
    if (c->attempts >= 3) {
      c->active = false;
      c->failed = true;
      event(std::string(c->what) + ": no COMMAND_ACK after 3 attempts");
      return;
    }
    c->command.confirmation = static_cast<std::uint8_t>(c->attempts);
    link_.send(c->command);
    ++c->attempts;
    c->last_sent_s = t;
  }

  // --- incoming ------------------------------------------------------------------------------
  void handle(const Frame& f) {
    if (f.message_id == kIdHeartbeat) {
      Heartbeat hb;
      decode(f, &hb);
      // The first heartbeat of a flight controller (not a GCS or another companion) is ours.
      if (!vehicle_known_ && hb.autopilot != kMavAutopilotInvalid) {
        vehicle_known_ = true;
        report_.vehicle_system_id = f.system_id;
        report_.vehicle_component_id = f.component_id;
        report_.vehicle_autopilot = hb.autopilot;
        // An on-board computer shares its vehicle's system id (component 191).
        link_.set_system_id(f.system_id);
        char text[160];
        std::snprintf(text, sizeof(text),
                      "vehicle heartbeat: system %u component %u, autopilot %u (%s), type %u, "
                      "on %s",
                      f.system_id, f.component_id, hb.autopilot,
                      hb.autopilot == kMavAutopilotPx4             ? "PX4"
                      : hb.autopilot == kMavAutopilotArdupilotmega ? "ArduPilot"
                                                                   : "other",
                      hb.type, link_.describe().c_str());
        event(text);
      }
      if (!from_vehicle(f)) return;
      last_heard_s_ = now_s();
      const bool armed = (hb.base_mode & kMavModeFlagSafetyArmed) != 0;
      const std::uint32_t mode = hb.custom_mode;
      if (armed != vehicle_armed_ || mode != vehicle_mode_) {
        char text[96];
        std::snprintf(text, sizeof(text), "vehicle %s, custom mode 0x%08x%s",
                      armed ? "armed" : "disarmed", static_cast<unsigned>(mode),
                      in_offboard_mode(mode) ? " (offboard)" : "");
        event(text);
      }
      vehicle_armed_ = armed;
      vehicle_mode_ = mode;
      return;
    }
    if (!from_vehicle(f)) return;
    last_heard_s_ = now_s();
    switch (f.message_id) {
      case kIdOdometry: {
        Odometry m;
        decode(f, &m);
        on_state_message(static_cast<std::int64_t>(m.time_usec) * 1000, [&](double t, VehicleState* s) {
          return state_from_odometry(m, t, s);
        });
        uses_odometry_ = true;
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
        on_state_message(static_cast<std::int64_t>(p.time_boot_ms) * 1'000'000,
                         [&](double t, VehicleState* s) {
                           return state_from_position_attitude(p, attitude_, t, s);
                         });
        break;
      }
      case kIdCommandAck: {
        CommandAck ack;
        decode(f, &ack);
        on_ack(ack);
        break;
      }
      case kIdTimesync: {
        Timesync ts;
        decode(f, &ts);
        if (ts.tc1 == 0) {
          // The vehicle asks for our clock: answer (PX4 does this to sync with us).
          link_.send(timesync_answer(ts, now_ns(), f.system_id, f.component_id));
        } else {
          clock_.on_timesync_answer(ts.ts1, ts.tc1, now_ns());
          if (clock_.synced() && !report_.clock_synchronised) event("clock synchronised (TIMESYNC)");
          report_.clock_synchronised = clock_.synced();
        }
        break;
      }
      case kIdStatustext: {
        Statustext st;
        decode(f, &st);
        std::string text(st.text.data(), std::find(st.text.begin(), st.text.end(), '\0'));
        event("autopilot says (severity " + std::to_string(st.severity) + "): " + text);
        break;
      }
      default:
        break;
    }
  }

  bool from_vehicle(const Frame& f) const {
    return vehicle_known_ && f.system_id == report_.vehicle_system_id &&
           f.component_id == report_.vehicle_component_id;
  }

  template <typename Convert>
  void on_state_message(std::int64_t vehicle_ns, Convert&& convert) {
    const std::int64_t arrival_ns = now_ns();
    const double state_local_s = static_cast<double>(clock_.ours(vehicle_ns, arrival_ns)) * 1e-9;
    VehicleState s;
    if (!convert(state_local_s - t0_s_, &s)) {
      ++bad_states_;
      return;
    }
    if (!have_state_) {
      t0_s_ = static_cast<double>(arrival_ns) * 1e-9;
      s.time_s = state_local_s - t0_s_;
      have_state_ = true;
    }
    latest_ = s;
    fresh_ = true;
    arrival_s_ = static_cast<double>(arrival_ns) * 1e-9;
    if (ages_ms_.size() < ages_ms_.capacity()) {
      ages_ms_.push_back((arrival_s_ - state_local_s) * 1e3);
    }
  }

  void on_ack(const CommandAck& ack) {
    for (PendingCommand* c : {&interval_odometry_, &interval_attitude_, &interval_position_,
                              &arm_command_, &mode_command_}) {
      if (!c->active || c->command.command != ack.command) continue;
      // SET_MESSAGE_INTERVAL acks do not say which message: the oldest waiting one is meant.
      c->active = false;
      c->accepted = ack.result == kResultAccepted;
      c->failed = !c->accepted;
      event(std::string(c->what) + ": " + result_name(ack.result));
      return;
    }
  }

  bool in_offboard_mode(std::uint32_t mode) const {
    if (report_.vehicle_autopilot == kMavAutopilotArdupilotmega) {
      return mode == kArduCopterGuidedNoGps;
    }
    return ((mode >> kPx4MainModeShift) & 0xFF) == kPx4MainModeOffboard;
  }

  /// Polls the link for up to timeout_s, then does the periodic sends.
  void pump(double timeout_s) {
    const auto us = static_cast<std::int64_t>(std::max(0.0, timeout_s) * 1e6);
    link_.poll(us, [this](const Frame& f) { handle(f); });
    // Drain whatever else is already waiting, without blocking.
    for (int i = 0; i < 64 && link_.poll(0, [this](const Frame& f) { handle(f); }) > 0; ++i) {
    }
    housekeeping();
  }

  // --- phases --------------------------------------------------------------------------------
  bool wait_for_heartbeat() {
    event("waiting for a vehicle heartbeat on " + link_.describe());
    const double deadline = now_s() + settings_.heartbeat_timeout_s;
    while (!vehicle_known_) {
      if (stop_) return end(OffboardEnd::kInterrupted, "interrupted while waiting"), false;
      if (now_s() > deadline) {
        char text[200];
        std::snprintf(text, sizeof(text),
                      "no heartbeat from a flight controller within %.1f s on %s: is the "
                      "autopilot connected and sending to this address?",
                      settings_.heartbeat_timeout_s, link_.describe().c_str());
        return end(OffboardEnd::kNoHeartbeat, text), false;
      }
      pump(0.05);
    }
    last_heard_s_ = now_s();
    // Ask for the state at the control rate (MAV_CMD_SET_MESSAGE_INTERVAL, interval in us).
    const float interval_us = static_cast<float>(1e6 / scenario_.control_rate_hz);
    start_command(&interval_odometry_, "stream ODOMETRY (SET_MESSAGE_INTERVAL)",
                  kCmdSetMessageInterval, {static_cast<float>(kIdOdometry), interval_us, 0, 0, 0, 0, 0});
    return true;
  }

  bool wait_for_state() {
    const double deadline = now_s() + settings_.odometry_timeout_s;
    bool asked_fallback = false;
    while (!have_state_) {
      if (stop_) return end(OffboardEnd::kInterrupted, "interrupted while waiting"), false;
      if (now_s() > deadline) {
        return end(OffboardEnd::kNoOdometry,
                   "no usable ODOMETRY or LOCAL_POSITION_NED + ATTITUDE_QUATERNION from the "
                   "vehicle within " + std::to_string(settings_.odometry_timeout_s) +
                       " s (frames in LOCAL_NED/LOCAL_FRD, velocity in BODY_FRD or the same frame)"),
               false;
      }
      // ODOMETRY refused, or not arriving after a second: ask for the two older messages.
      const bool odometry_refused = interval_odometry_.failed;
      if (!asked_fallback && (odometry_refused || now_s() > deadline - settings_.odometry_timeout_s + 1.0) &&
          !interval_odometry_.active) {
        asked_fallback = true;
        const float interval_us = static_cast<float>(1e6 / scenario_.control_rate_hz);
        start_command(&interval_attitude_, "stream ATTITUDE_QUATERNION (SET_MESSAGE_INTERVAL)",
                      kCmdSetMessageInterval,
                      {static_cast<float>(kIdAttitudeQuaternion), interval_us, 0, 0, 0, 0, 0});
        start_command(&interval_position_, "stream LOCAL_POSITION_NED (SET_MESSAGE_INTERVAL)",
                      kCmdSetMessageInterval,
                      {static_cast<float>(kIdLocalPositionNed), interval_us, 0, 0, 0, 0, 0});
      }
      pump(0.01);
    }
    event(std::string("first state (") + (uses_odometry_ ? "ODOMETRY" : "LOCAL_POSITION_NED + ATTITUDE_QUATERNION") +
          "): the reference clock starts");
    last_tick_s_ = now_s() - 1.0;
    return true;
  }

  void control_loop() {
    const double period = 1.0 / scenario_.control_rate_hz;
    // On the ground (a take-off first, or the scenario says so) the ramp alone admits the
    // observer's force: the ground's reaction must not pass as a disturbance.
    const bool on_ground = scenario_.trajectory->phase(0.0) == TrajectoryPhase::kTakeoff ||
                           (scenario_.initial_state && scenario_.initial_state->on_ground);
    loop_.reset(hover_command(), latest_, on_ground);
    bool stale = false;
    while (!ended_) {
      if (stop_) {
        event("interrupted: hover set-points, then stop");
        hover_then_stop(OffboardEnd::kInterrupted, "SIGINT/SIGTERM");
        return;
      }
      if (flight_s() >= settings_.duration_s) {
        hover_then_stop(OffboardEnd::kDuration, "flew the scenario's duration");
        return;
      }
      if (now_s() - last_heard_s_ > settings_.link_timeout_s) {
        char text[300];
        std::snprintf(text, sizeof(text),
                      "nothing from the vehicle for %.2f s: stopped commanding; the autopilot's "
                      "offboard-loss failsafe takes over (PX4: COM_OF_LOSS_T, COM_OBL_RC_ACT; "
                      "ArduPilot: GUID_TIMEOUT)",
                      now_s() - last_heard_s_);
        end(OffboardEnd::kLinkLost, text);
        return;
      }
      // Tick on each new state (at most at the control rate), or on our own clock when the
      // state is half a period late, so the watchdog still runs through a gap.
      const double since = now_s() - last_tick_s_;
      if ((fresh_ && since >= 0.5 * period) || since >= 1.5 * period) {
        const bool was_fresh = fresh_;
        tick();
        const bool now_stale = report_.run.ticks.back().status == ControllerStatus::kStaleState;
        if (now_stale && !stale) {
          event("state stale (no valid odometry for " +
                std::to_string(scenario_.watchdog.timeout_s) + " s): hover");
        }
        if (!now_stale && stale) {
          ++report_.odometry_gaps;
          event("state fresh again: tracking resumes");
        }
        stale = now_stale;
        (void)was_fresh;
        continue;
      }
      const double wait = fresh_ ? 0.5 * period - since : 1.5 * period - since;
      pump(std::max(0.0, std::min(wait, 0.002)));
    }
  }

  AttitudeCommand hover_command() const { return mavmpc::hover_command(model_); }

  void tick() {
    const double t = flight_s();
    const bool fresh = fresh_;
    fresh_ = false;
    TickRecord rec;
    rec.time_s = t;
    rec.odometry_fresh = fresh;
    // The runner's tick (experiment/outer_loop.hpp): observer, F_ext ramp, integral action, the
    // predictor from the message's TIMESYNC-corrected stamp to t + delay, and the controller.
    const ControllerOutput out = loop_.tick(t, fresh ? &latest_ : nullptr, true, &rec);
    rec.truth = loop_.accepted();  // no ground truth on a vehicle: its own estimate
    send_setpoint(out.command);
    if (fresh && latencies_us_.size() < latencies_us_.capacity()) {
      latencies_us_.push_back((now_s() - arrival_s_) * 1e6);
    }
    loop_.command_sent(t, out.command);
    last_tick_s_ = now_s();
    if (report_.run.ticks.size() < report_.run.ticks.capacity()) report_.run.ticks.push_back(rec);
    ++setpoints_sent_;
    manage_mode(t);
    check_safety(rec);
  }

  void send_setpoint(const AttitudeCommand& command) {
    const double yaw = euler_from_quaternion(loop_.accepted().attitude).yaw_rad;
    // The heading set-point moves with the commanded rate, from the current heading.
    SetAttitudeTarget sp =
        setpoint_from_command(command, wrap_angle(yaw + command.yaw_rate_radps / scenario_.control_rate_hz), throttle_);
    sp.time_boot_ms = static_cast<std::uint32_t>(now_s() * 1e3);
    sp.target_system = report_.vehicle_system_id;
    sp.target_component = report_.vehicle_component_id;
    link_.send(sp);
  }

  /// Arming and the mode switch, once set-points have streamed for a while (PX4 refuses
  /// offboard otherwise).
  void manage_mode(double t) {
    if (t < settings_.stream_before_mode_s) return;
    if (settings_.arm && !vehicle_armed_ && !arm_command_.active && !arm_command_.accepted) {
      if (arm_command_.failed) {
        return end(OffboardEnd::kCommandRefused, "the vehicle refused to arm");
      }
      start_command(&arm_command_, "arm (COMPONENT_ARM_DISARM)", kCmdComponentArmDisarm,
                    {1, 0, 0, 0, 0, 0, 0});
      return;
    }
    if (settings_.arm && !vehicle_armed_) return;
    if (settings_.offboard && !in_offboard_mode(vehicle_mode_) && !mode_command_.active &&
        !mode_command_.accepted) {
      if (mode_command_.failed) {
        return end(OffboardEnd::kCommandRefused, "the vehicle refused the offboard mode");
      }
      const bool ardupilot = report_.vehicle_autopilot == kMavAutopilotArdupilotmega;
      const float custom = ardupilot ? static_cast<float>(kArduCopterGuidedNoGps)
                                     : static_cast<float>(kPx4MainModeOffboard);
      start_command(&mode_command_,
                    ardupilot ? "GUIDED_NOGPS mode (DO_SET_MODE)" : "OFFBOARD mode (DO_SET_MODE)",
                    kCmdDoSetMode,
                    {static_cast<float>(kMavModeFlagCustomModeEnabled), custom, 0, 0, 0, 0, 0});
    }
  }

  void check_safety(const TickRecord& rec) {
    const SafetyLimits& lim = scenario_.safety;
    char text[200] = {0};
    if (tilt_rad(rec.truth) > lim.max_tilt_rad) {
      std::snprintf(text, sizeof(text), "estimated tilt %.0f deg beyond %.0f deg",
                    tilt_rad(rec.truth) * 180 / kPi, lim.max_tilt_rad * 180 / kPi);
    } else if ((rec.truth.position_m - rec.reference.position_m).norm() >
               lim.max_position_error_m) {
      std::snprintf(text, sizeof(text), "estimate %.2f m from the reference (limit %.2f m)",
                    (rec.truth.position_m - rec.reference.position_m).norm(),
                    lim.max_position_error_m);
    }
    if (text[0] != '\0') {
      report_.run.summary.crashed = true;
      report_.run.summary.crash_reason = text;
      end(OffboardEnd::kSafetyLimit, std::string(text) + ": stopped commanding");
    }
  }

  void hover_then_stop(OffboardEnd why, const std::string& detail) {
    const double until = now_s() + settings_.shutdown_hover_s;
    const double period = 1.0 / scenario_.control_rate_hz;
    while (now_s() < until) {
      send_setpoint(hover_command());
      pump(period);
    }
    end(why, detail);
  }

  void finish() {
    RunResult& run = report_.run;
    const bool crashed = run.summary.crashed;
    const std::string reason = run.summary.crash_reason;
    run.summary = summarize(scenario_, run.ticks);
    run.summary.crashed = crashed;
    run.summary.crash_reason = reason;
    report_.link = link_.stats();
    report_.odometry_age_ms = timing_stats(ages_ms_);
    report_.loop_latency_us = timing_stats(latencies_us_);
    if (bad_states_ > 0) event(std::to_string(bad_states_) + " state messages could not be used");
  }

  const Scenario& scenario_;
  MavlinkLink& link_;
  const OffboardSettings& settings_;
  const std::atomic<bool>& stop_;
  const std::function<void(const std::string&)>& on_event_;
  VehicleParams model_;
  ThrottleMap throttle_;
  OuterLoop loop_;
  Clock::time_point start_;
  OffboardReport report_;
  ClockOffset clock_;

  bool ended_ = false;
  bool vehicle_known_ = false;
  bool vehicle_armed_ = false;
  std::uint32_t vehicle_mode_ = 0;
  double last_heard_s_ = 0.0;
  double next_heartbeat_s_ = 0.0;
  double next_timesync_s_ = 0.0;
  PendingCommand interval_odometry_, interval_attitude_, interval_position_, arm_command_,
      mode_command_;

  bool uses_odometry_ = false;
  AttitudeQuaternion attitude_;
  bool have_attitude_ = false;
  bool have_state_ = false;
  bool fresh_ = false;
  double t0_s_ = 0.0;
  double arrival_s_ = 0.0;
  double last_tick_s_ = 0.0;
  VehicleState latest_;
  long setpoints_sent_ = 0;
  long bad_states_ = 0;
  std::vector<double> ages_ms_;
  std::vector<double> latencies_us_;
};

}  // namespace

OffboardReport fly_offboard(const Scenario& scenario, Controller& controller, MavlinkLink& link,
                            const OffboardSettings& settings, const std::atomic<bool>& stop,
                            const std::function<void(const std::string&)>& on_event) {
  settings.validate();
  if (!scenario.vehicle.mavlink) {
    throw ConfigError(scenario.source + ": vehicle '" + scenario.vehicle.name +
                      "' has no 'mavlink:' section (hover_throttle, thrust_model_factor): "
                      "`mavmpc fly` needs the throttle map; see the README");
  }
  if (settings.link_timeout_s <= scenario.watchdog.timeout_s) {
    throw ConfigError("mavmpc fly: '--link-timeout' = " + format_number(settings.link_timeout_s) +
                      ": must exceed the scenario's controller.stale_state_timeout_s (" +
                      format_number(scenario.watchdog.timeout_s) + " s)");
  }
  Session session(scenario, controller, link, settings, stop, on_event);
  return session.run();
}

}  // namespace mavmpc::mavlink
