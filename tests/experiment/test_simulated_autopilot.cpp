// `mavmpc sim`'s vehicle as PX4 behaves towards an offboard computer: it obeys only what is
// addressed to it, and a link outage sends and accepts nothing. The vehicle runs in real time
// on a scripted transport: every test message arrives in the first read (simulated time 0), so
// what happens is fixed in simulated time and the checks do not depend on the machine's speed.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "mavmpc/experiment/scenario.hpp"
#include "mavmpc/experiment/simulated_autopilot.hpp"
#include "mavmpc/mavlink/conversions.hpp"
#include "mavmpc/model/command_limits.hpp"

namespace mavmpc::mavlink {
namespace {

struct Wire {
  std::vector<std::uint8_t> to_vehicle;  // handed over in the vehicle's first read
  std::vector<Frame> from_vehicle;
  FrameParser parser;
};

class ScriptedGroundStation : public Transport {
 public:
  explicit ScriptedGroundStation(Wire* wire) : wire_(wire) {}
  bool send(const std::uint8_t* data, std::size_t length) override {
    wire_->parser.parse(data, length, [this](const Frame& f) { wire_->from_vehicle.push_back(f); });
    return true;
  }
  long receive(std::uint8_t* buffer, std::size_t capacity, std::int64_t timeout_us) override {
    if (!wire_->to_vehicle.empty()) {
      const std::size_t n = std::min(capacity, wire_->to_vehicle.size());
      std::copy(wire_->to_vehicle.begin(), wire_->to_vehicle.begin() + static_cast<long>(n),
                buffer);
      wire_->to_vehicle.erase(wire_->to_vehicle.begin(),
                              wire_->to_vehicle.begin() + static_cast<long>(n));
      return static_cast<long>(n);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(std::min<std::int64_t>(timeout_us, 500)));
    return 0;
  }
  std::string describe() const override { return "scripted ground station"; }

 private:
  Wire* wire_;
};

template <typename Message>
void queue(const Message& m, std::uint8_t seq, Wire* wire) {
  std::uint8_t payload[kMaxPayloadLength];
  std::uint8_t frame[kMaxFrameLength];
  const std::size_t n = encode(m, payload);
  const std::size_t len =
      encode_frame(seq, 1, kCompIdOnboardComputer, message_id(m), payload, n, frame);
  wire->to_vehicle.insert(wire->to_vehicle.end(), frame, frame + len);
}

CommandLong stream_request(std::uint32_t id, std::uint8_t system, std::uint8_t component) {
  CommandLong c;
  c.command = kCmdSetMessageInterval;
  c.param[0] = static_cast<float>(id);
  c.param[1] = 10000.0f;  // every 10 ms
  c.target_system = system;
  c.target_component = component;
  return c;
}

SetAttitudeTarget hover_setpoint(const Scenario& s, std::uint8_t system, std::uint8_t component) {
  const ThrottleMap throttle(*s.vehicle.mavlink, s.vehicle.hover_thrust_n());
  SetAttitudeTarget m = setpoint_from_command(hover_command(s.vehicle), 0.0, throttle,
                                              AttitudeSetpointStyle::kYawRateOnly);  // PX4's
  m.target_system = system;
  m.target_component = component;
  return m;
}

Scenario short_hover(double duration_s) {
  Scenario s = load_scenario_file(MAVMPC_SOURCE_DIR "/config/scenarios/hover_no_wind.yaml");
  s.duration_s = duration_s;
  return s;
}

SimulatedAutopilotReport fly_scripted(const Scenario& s, const SimulatedAutopilotSettings& settings,
                                      Wire* wire) {
  MavlinkLink link(std::make_unique<ScriptedGroundStation>(wire), 1, kCompIdAutopilot1);
  const std::atomic<bool> stop{false};
  return run_simulated_autopilot(s, link, settings, stop, nullptr);
}

std::vector<Frame> frames_of(const Wire& wire, std::uint32_t id) {
  std::vector<Frame> out;
  for (const Frame& f : wire.from_vehicle) {
    if (f.message_id == id) out.push_back(f);
  }
  return out;
}

TEST(SimulatedAutopilot, ObeysOnlyWhatIsAddressedToItsSystemAndComponent) {
  const Scenario s = short_hover(0.3);
  Wire wire;
  std::uint8_t seq = 0;
  // The vehicle is system 1, component 1 (autopilot); 0 is a broadcast in either field.
  queue(stream_request(kIdOdometry, 2, 1), seq++, &wire);            // another vehicle
  queue(stream_request(kIdLocalPositionNed, 1, 99), seq++, &wire);   // another component
  queue(stream_request(kIdAttitudeQuaternion, 1, 0), seq++, &wire);  // every component of ours
  queue(hover_setpoint(s, 2, 1), seq++, &wire);
  queue(hover_setpoint(s, 1, 42), seq++, &wire);
  queue(hover_setpoint(s, 0, 0), seq++, &wire);
  queue(hover_setpoint(s, 1, 1), seq++, &wire);
  Timesync request;
  request.ts1 = 123456;
  request.target_system = 3;
  queue(request, seq++, &wire);
  request.target_system = 1;
  request.target_component = 1;
  queue(request, seq++, &wire);
  SimulatedAutopilotSettings settings;
  settings.margin_s = 0.0;
  const SimulatedAutopilotReport r = fly_scripted(s, settings, &wire);

  EXPECT_EQ(r.setpoints_received, 2);  // the broadcast and ours
  EXPECT_EQ(r.setpoints_rejected, 0);  // the others are not ours to judge
  const std::vector<Frame> acks = frames_of(wire, kIdCommandAck);
  ASSERT_EQ(acks.size(), 1u) << "commands for others get no answer";
  CommandAck ack;
  decode(acks[0], &ack);
  EXPECT_EQ(ack.command, kCmdSetMessageInterval);
  EXPECT_EQ(ack.result, kResultAccepted);
  EXPECT_TRUE(frames_of(wire, kIdOdometry).empty());
  EXPECT_TRUE(frames_of(wire, kIdLocalPositionNed).empty());
  EXPECT_GE(frames_of(wire, kIdAttitudeQuaternion).size(), 20u);  // 100 Hz for 0.3 s
  const std::vector<Frame> answers = frames_of(wire, kIdTimesync);
  ASSERT_EQ(answers.size(), 1u);
  Timesync answer;
  decode(answers[0], &answer);
  EXPECT_EQ(answer.ts1, 123456);
}

TEST(SimulatedAutopilot, AnOutageSendsNothingNotEvenTheFailsafeHeartbeat) {
  // Offboard at t = 0 with one set-point, then nothing: the offboard-loss failsafe fires at
  // t = 0.5 s, inside the outage [0.2, 1.4) s. It must not be heard until the outage is over.
  const Scenario s = short_hover(1.6);
  Wire wire;
  std::uint8_t seq = 0;
  queue(stream_request(kIdOdometry, 1, 1), seq++, &wire);
  queue(hover_setpoint(s, 1, 1), seq++, &wire);
  CommandLong offboard;
  offboard.command = kCmdDoSetMode;
  offboard.param[0] = kMavModeFlagCustomModeEnabled;
  offboard.param[1] = static_cast<float>(kPx4MainModeOffboard);
  offboard.target_system = 1;
  offboard.target_component = 1;
  queue(offboard, seq++, &wire);
  SimulatedAutopilotSettings settings;
  settings.margin_s = 0.0;
  settings.outages.push_back({0.2, 1.2});
  const SimulatedAutopilotReport r = fly_scripted(s, settings, &wire);

  const bool failsafe = std::any_of(r.events.begin(), r.events.end(), [](const std::string& e) {
    return e.find("failsafe") != std::string::npos;
  });
  ASSERT_TRUE(failsafe) << "the scenario must reach the failsafe";
  // The send order shows what went out in the outage: everything between the last odometry
  // before it and the first after it.
  const auto stamp_s = [](const Frame& f) {
    Odometry o;
    decode(f, &o);
    return static_cast<double>(o.time_usec) * 1e-6;
  };
  std::size_t last_before = 0;
  std::size_t first_after = wire.from_vehicle.size();
  for (std::size_t i = 0; i < wire.from_vehicle.size(); ++i) {
    const Frame& f = wire.from_vehicle[i];
    if (f.message_id != kIdOdometry) continue;
    const double t = stamp_s(f);
    EXPECT_FALSE(t > 0.21 && t < 1.39) << "odometry stamped " << t << " s sent in the outage";
    if (t < 0.21) last_before = i;
    if (t > 1.39 && first_after == wire.from_vehicle.size()) first_after = i;
  }
  ASSERT_LT(first_after, wire.from_vehicle.size());
  // In between at most the 1 Hz heartbeat due at 1.0 s, sent as the outage ends.
  EXPECT_LE(first_after - last_before - 1, 1u);
  // Heartbeats: at t = 0, on the switch to offboard, and the one due at 1.0 s sent at 1.4 s.
  EXPECT_EQ(frames_of(wire, kIdHeartbeat).size(), 3u);
}

}  // namespace
}  // namespace mavmpc::mavlink
