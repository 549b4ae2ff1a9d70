#include "mavmpc/experiment/simulated_autopilot.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/mavlink/conversions.hpp"
#include "mavmpc/mavlink/ned_frames.hpp"
#include "mavmpc/mavlink/throttle_map.hpp"
#include "mavmpc/model/command_limits.hpp"
#include "mavmpc/sim/multirotor_sim.hpp"
#include "mavmpc/sim/odometry_sensor.hpp"

namespace mavmpc::mavlink {

void SimulatedAutopilotSettings::validate() const {
  const std::string w = "mavmpc sim";
  require_in_range(w, "--offboard-loss-timeout", offboard_loss_timeout_s, {0.0, 10.0, false, true});
  require_in_range(w, "--exit-after-silence", exit_after_silence_s, {0.0, 600.0, false, true});
  require_in_range(w, "margin_s", margin_s, Range::closed(0.0, 3600.0));
  for (const LinkOutage& o : outages) {
    require_in_range(w, "--outage start", o.start_s, Range::closed(0.0, 86400.0));
    require_in_range(w, "--outage duration", o.duration_s, {0.0, 3600.0, false, true});
  }
}

namespace {

using Clock = std::chrono::steady_clock;
// The sensor's and the fault injector's streams are salted as in the closed-loop runner, so the
// same seed gives the same noise in `mavmpc run` and `mavmpc sim`.
constexpr std::uint64_t kSensorSeedSalt = 0x9E3779B97F4A7C15ull;

class SimulatedVehicle {
 public:
  SimulatedVehicle(const Scenario& scenario, MavlinkLink& link,
                   const SimulatedAutopilotSettings& settings, const std::atomic<bool>& stop,
                   const std::function<void(const std::string&)>& on_event)
      : scenario_(scenario),
        link_(link),
        settings_(settings),
        stop_(stop),
        on_event_(on_event),
        plant_(scenario.vehicle, scenario.sim, scenario.wind, scenario.seed),
        sensor_(scenario.sensor, plant_.step_s(), scenario.seed ^ kSensorSeedSalt),
        throttle_(*scenario.vehicle.mavlink, scenario.vehicle.hover_thrust_n()) {
    VehicleState initial;
    const ReferencePoint start = scenario.trajectory->sample(0.0);
    initial.position_m = start.position_m + settings.start_offset_m;
    initial.attitude = quaternion_from_euler({0.0, 0.0, start.yaw_rad});
    plant_.reset(initial);
    plant_.set_external_force(scenario.external_force_n);
    hold_ = hover();
    plant_.set_command(hold_);
    const double end_s = scenario.duration_s + settings.margin_s;
    report_.samples.reserve(static_cast<std::size_t>(end_s * scenario.control_rate_hz) + 16);
  }

  SimulatedAutopilotReport run() {
    const double dt = plant_.step_s();
    const int log_every = std::max(
        1, static_cast<int>(std::lround(scenario_.sim.rate_hz / scenario_.control_rate_hz)));
    const auto wall0 = Clock::now();
    event("simulated " + scenario_.vehicle.name + " (PX4-like autopilot, system 1) on " +
          link_.describe() + ": hovering, armed, position-hold mode");
    for (std::int64_t k = 0;; ++k) {
      const double t = plant_.time_s();
      if (stop_) return finish("interrupted");
      if (t > scenario_.duration_s + settings_.margin_s) {
        return finish("scenario duration plus margin reached");
      }
      if (got_setpoint_ && t - last_setpoint_s_ > settings_.exit_after_silence_s) {
        return finish("no set-points for " + std::to_string(settings_.exit_after_silence_s) + " s");
      }
      // Wall-clock pacing: serve the link until this step is due.
      const auto due = wall0 + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(k * dt));
      for (;;) {
        const auto now = Clock::now();
        if (now >= due) {
          if (now - due > std::chrono::milliseconds(5)) ++report_.realtime_overruns;
          break;
        }
        const auto wait_us =
            std::chrono::duration_cast<std::chrono::microseconds>(due - now).count();
        link_.poll(wait_us, [this](const Frame& f) { handle(f); });
      }
      apply_mode(t);
      plant_.step();
      const VehicleState truth = plant_.state();
      if (!is_finite(truth) || tilt_rad(truth) > scenario_.safety.max_tilt_rad) {
        report_.crashed = true;
        char text[120];
        std::snprintf(text, sizeof(text), "%s at t = %.2f s",
                      is_finite(truth) ? "flipped" : "non-finite state", plant_.time_s());
        report_.crash_reason = text;
        return finish(std::string("crashed: ") + text);
      }
      if (scenario_.safety.min_altitude_m &&
          truth.position_m.z() < *scenario_.safety.min_altitude_m) {
        report_.crashed = true;
        char text[120];
        std::snprintf(text, sizeof(text), "hit the ground (z = %.3f m) at t = %.2f s",
                      truth.position_m.z(), plant_.time_s());
        report_.crash_reason = text;
        return finish(std::string("crashed: ") + text);
      }
      VehicleState measurement;
      const bool sampled = sensor_.update(truth, &measurement);
      const bool silent = in_outage(plant_.time_s());
      if (silent != was_silent_) {
        event(silent ? "link outage: sending nothing" : "link outage over");
        was_silent_ = silent;
      }
      if (sampled && !silent) stream_state(measurement);
      if (!silent && plant_.time_s() >= next_heartbeat_s_) {
        send_heartbeat();
        next_heartbeat_s_ = plant_.time_s() + 1.0;
      }
      if ((k + 1) % log_every == 0 && report_.samples.size() < report_.samples.capacity()) {
        report_.samples.push_back(
            {plant_.time_s(), truth, applied_, offboard_, armed_, failsafe_, silent});
      }
    }
  }

 private:
  AttitudeCommand hover() const { return hover_command(scenario_.vehicle); }

  void event(const std::string& text) {
    char stamp[32];
    std::snprintf(stamp, sizeof(stamp), "[sim %8.3f s] ", plant_.time_s());
    report_.events.push_back(stamp + text);
    if (on_event_) on_event_(report_.events.back());
  }

  /// Everything the vehicle sends goes through here: an outage sends nothing, not even the
  /// failsafe's heartbeat or an answer.
  template <typename Message>
  void send(const Message& m) {
    if (!in_outage(plant_.time_s())) link_.send(m);
  }

  /// Addressed to us: our system and component, 0 in either being a broadcast (as PX4's
  /// receiver checks target_system/target_component).
  bool addressed_to_us(std::uint8_t target_system, std::uint8_t target_component) const {
    return (target_system == 0 || target_system == link_.system_id()) &&
           (target_component == 0 || target_component == link_.component_id());
  }

  bool in_outage(double t) const {
    for (const LinkOutage& o : settings_.outages) {
      if (t >= o.start_s && t < o.start_s + o.duration_s) return true;
    }
    return false;
  }

  std::uint32_t custom_mode() const {
    return (offboard_ ? kPx4MainModeOffboard : kPx4MainModePosctl) << kPx4MainModeShift;
  }

  void send_heartbeat() {
    Heartbeat hb;
    hb.custom_mode = custom_mode();
    hb.type = scenario_.vehicle.rotors.size() == 6 ? kMavTypeHexarotor : kMavTypeQuadrotor;
    hb.autopilot = kMavAutopilotPx4;
    hb.base_mode = kMavModeFlagCustomModeEnabled | (armed_ ? kMavModeFlagSafetyArmed : 0);
    hb.system_status = armed_ ? kMavStateActive : kMavStateStandby;
    send(hb);
  }

  void stream_state(const VehicleState& m) {
    const double t = plant_.time_s();
    // The message's own time stamp is the time the estimate refers to (latency included).
    const auto stamp_us = static_cast<std::uint64_t>(std::max(0.0, m.time_s) * 1e6);
    if (odometry_interval_s_ > 0 &&
        t - last_odometry_s_ >= odometry_interval_s_ - 0.5 * plant_.step_s()) {
      send(odometry_from_state(m, stamp_us));
      last_odometry_s_ = t;
    }
    if (attitude_interval_s_ > 0 &&
        t - last_attitude_s_ >= attitude_interval_s_ - 0.5 * plant_.step_s()) {
      const Odometry o = odometry_from_state(m, stamp_us);
      AttitudeQuaternion a;
      a.time_boot_ms = static_cast<std::uint32_t>(stamp_us / 1000);
      a.q1 = o.q[0];
      a.q2 = o.q[1];
      a.q3 = o.q[2];
      a.q4 = o.q[3];
      a.rollspeed = o.rollspeed;
      a.pitchspeed = o.pitchspeed;
      a.yawspeed = o.yawspeed;
      send(a);
      last_attitude_s_ = t;
    }
    if (position_interval_s_ > 0 &&
        t - last_position_s_ >= position_interval_s_ - 0.5 * plant_.step_s()) {
      LocalPositionNed p;
      p.time_boot_ms = static_cast<std::uint32_t>(stamp_us / 1000);
      const Vec3 pos = ned_from_enu(m.position_m);
      const Vec3 vel = ned_from_enu(m.velocity_mps);
      p.x = static_cast<float>(pos.x());
      p.y = static_cast<float>(pos.y());
      p.z = static_cast<float>(pos.z());
      p.vx = static_cast<float>(vel.x());
      p.vy = static_cast<float>(vel.y());
      p.vz = static_cast<float>(vel.z());
      send(p);
      last_position_s_ = t;
    }
  }

  void apply_mode(double t) {
    AttitudeCommand c = hold_;
    if (offboard_ && armed_) {
      if (t - last_setpoint_s_ <= settings_.offboard_loss_timeout_s) {
        c = setpoint_;  // holds the last set-point until the loss timeout
      } else {
        // PX4's offboard loss: out of offboard, level and hold (COM_OBL_RC_ACT = hold).
        offboard_ = false;
        failsafe_ = true;
        event("offboard set-points lost for " + std::to_string(settings_.offboard_loss_timeout_s) +
              " s: failsafe, level hover");
        send_heartbeat();
      }
    }
    if (!armed_) c.thrust_n = 0.0;
    applied_ = c;
    plant_.set_motors_armed(armed_);
    plant_.set_command(c);
  }

  void ack(const CommandLong& c, std::uint8_t result, std::uint8_t to_system,
           std::uint8_t to_component) {
    CommandAck a;
    a.command = c.command;
    a.result = result;
    a.target_system = to_system;
    a.target_component = to_component;
    send(a);
  }

  void handle(const Frame& f) {
    if (in_outage(plant_.time_s())) return;  // an outage cuts both ways
    switch (f.message_id) {
      case kIdSetAttitudeTarget: {
        SetAttitudeTarget m;
        decode(f, &m);
        if (!addressed_to_us(m.target_system, m.target_component)) return;
        AttitudeCommand c;
        double yaw = 0.0;
        if (!command_from_setpoint(m, throttle_, &c, &yaw)) {
          ++report_.setpoints_rejected;
          return;
        }
        ++report_.setpoints_received;
        setpoint_ = c;
        last_setpoint_s_ = plant_.time_s();
        got_setpoint_ = true;
        break;
      }
      case kIdCommandLong: {
        CommandLong c;
        decode(f, &c);
        if (!addressed_to_us(c.target_system, c.target_component)) return;  // and no ACK
        on_command(c, f.system_id, f.component_id);
        break;
      }
      case kIdParamRequestRead: {
        // Like PX4: the learnt hover throttle is a parameter; unknown names get no answer.
        ParamRequestRead r;
        decode(f, &r);
        if (!addressed_to_us(r.target_system, r.target_component)) return;
        const std::string name(r.param_id.data(), strnlen(r.param_id.data(), r.param_id.size()));
        if (name == "MPC_THR_HOVER") {
          ParamValue v;
          v.param_id = r.param_id;
          v.param_value = static_cast<float>(scenario_.vehicle.mavlink->hover_throttle);
          v.param_type = 9;  // MAV_PARAM_TYPE_REAL32
          v.param_count = 1;
          send(v);
        }
        break;
      }
      case kIdTimesync: {
        Timesync ts;
        decode(f, &ts);
        if (ts.tc1 == 0 && addressed_to_us(ts.target_system, ts.target_component)) {
          const auto now_ns = static_cast<std::int64_t>(plant_.time_s() * 1e9);
          send(timesync_answer(ts, now_ns, f.system_id, f.component_id));
        }
        break;
      }
      default:
        break;
    }
  }

  void on_command(const CommandLong& c, std::uint8_t from_system, std::uint8_t from_component) {
    const double t = plant_.time_s();
    switch (c.command) {
      case kCmdSetMessageInterval: {
        const auto id = static_cast<std::uint32_t>(c.param[0]);
        const double interval_s = c.param[1] > 0 ? c.param[1] * 1e-6 : sensor_.period_s();
        double* slot = id == kIdOdometry && settings_.offer_odometry ? &odometry_interval_s_
                       : id == kIdAttitudeQuaternion                 ? &attitude_interval_s_
                       : id == kIdLocalPositionNed                   ? &position_interval_s_
                                                                     : nullptr;
        if (slot == nullptr) return ack(c, kResultUnsupported, from_system, from_component);
        *slot = c.param[1] < 0 ? 0.0 : std::max(interval_s, sensor_.period_s());
        event("streams message " + std::to_string(id) + " every " + std::to_string(*slot * 1e3) +
              " ms");
        return ack(c, kResultAccepted, from_system, from_component);
      }
      case kCmdComponentArmDisarm:
        armed_ = c.param[0] > 0.5f;
        event(armed_ ? "armed" : "disarmed");
        return ack(c, kResultAccepted, from_system, from_component);
      case kCmdDoSetMode: {
        const auto main_mode = static_cast<std::uint32_t>(c.param[1]);
        if (main_mode == kPx4MainModeOffboard) {
          // PX4 refuses offboard unless set-points already stream.
          if (!got_setpoint_ || t - last_setpoint_s_ > settings_.offboard_loss_timeout_s) {
            event("offboard refused: no set-points streaming");
            return ack(c, kResultDenied, from_system, from_component);
          }
          offboard_ = true;
          failsafe_ = false;
          event("offboard mode");
        } else if (main_mode == kPx4MainModePosctl) {
          offboard_ = false;
          event("position-hold mode");
        } else {
          return ack(c, kResultUnsupported, from_system, from_component);
        }
        send_heartbeat();
        return ack(c, kResultAccepted, from_system, from_component);
      }
      default:
        return ack(c, kResultUnsupported, from_system, from_component);
    }
  }

  SimulatedAutopilotReport finish(const std::string& why) {
    report_.end_reason = why;
    event("end: " + why);
    report_.link = link_.stats();
    return std::move(report_);
  }

  const Scenario& scenario_;
  MavlinkLink& link_;
  const SimulatedAutopilotSettings& settings_;
  const std::atomic<bool>& stop_;
  const std::function<void(const std::string&)>& on_event_;
  MultirotorSim plant_;
  OdometrySensor sensor_;
  ThrottleMap throttle_;
  SimulatedAutopilotReport report_;

  bool armed_ = true;  // airborne at the start, as after a pilot's take-off in position mode
  bool offboard_ = false;
  bool failsafe_ = false;
  bool got_setpoint_ = false;
  bool was_silent_ = false;
  double last_setpoint_s_ = -1e9;
  double next_heartbeat_s_ = 0.0;
  AttitudeCommand hold_;
  AttitudeCommand setpoint_;
  AttitudeCommand applied_;
  double odometry_interval_s_ = 0.0;
  double attitude_interval_s_ = 0.0;
  double position_interval_s_ = 0.0;
  double last_odometry_s_ = -1e9;
  double last_attitude_s_ = -1e9;
  double last_position_s_ = -1e9;
};

}  // namespace

SimulatedAutopilotReport run_simulated_autopilot(
    const Scenario& scenario, MavlinkLink& link, const SimulatedAutopilotSettings& settings,
    const std::atomic<bool>& stop, const std::function<void(const std::string&)>& on_event) {
  settings.validate();
  if (!scenario.vehicle.mavlink) {
    throw ConfigError(scenario.source + ": vehicle '" + scenario.vehicle.name +
                      "' has no 'mavlink:' section (hover_throttle, thrust_model_factor): "
                      "`mavmpc sim` needs the throttle map");
  }
  SimulatedVehicle vehicle(scenario, link, settings, stop, on_event);
  return vehicle.run();
}

}  // namespace mavmpc::mavlink
