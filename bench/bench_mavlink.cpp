// MAVLink v2 costs: encode (struct -> payload -> frame) and parse + decode (bytes -> frame ->
// struct) per message, and the in-process part of one `mavmpc fly` tick without the controller
// (ODOMETRY frame -> ENU state, command -> SET_ATTITUDE_TARGET frame), so the link's share of
// the odometry-to-set-point latency is known apart from the solver's. The end-to-end latency
// including the kernel's UDP path is measured by `mavmpc fly` itself (results.json
// link.odometry_to_setpoint_us) and printed by tests/mavlink/e2e_flight.py.
//
// Run: taskset -c 1 build/release/bench/mavmpc_bench --benchmark_filter=Mavlink
//        --benchmark_repetitions=10 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include "mavmpc/mavlink/codec.hpp"
#include "mavmpc/mavlink/conversions.hpp"
#include "mavmpc/mavlink/messages.hpp"
#include "mavmpc/mavlink/throttle_map.hpp"

namespace mavmpc::mavlink {
namespace {

Odometry sample_odometry() {
  VehicleState s;
  s.position_m = Vec3(1.2, -0.4, 2.0);
  s.velocity_mps = Vec3(0.3, 0.1, -0.2);
  s.attitude = quaternion_from_euler({0.05, -0.1, 0.7});
  s.body_rate_radps = Vec3(0.01, 0.02, 0.03);
  return odometry_from_state(s, 123456789);
}

SetAttitudeTarget sample_setpoint() {
  ThrottleMapSettings t;
  t.hover_throttle = 0.634;
  t.thrust_model_factor = 1.0;
  return setpoint_from_command(AttitudeCommand{0.1, -0.2, 0.3, 30.0}, 0.7, ThrottleMap(t, 33.55),
                               AttitudeSetpointStyle::kYawRateOnly);
}

template <typename M>
void encode_message(benchmark::State& state, const M& m) {
  std::uint8_t payload[kMaxPayloadLength];
  std::uint8_t frame[kMaxFrameLength];
  std::uint8_t seq = 0;
  for (auto _ : state) {
    const std::size_t n = encode(m, payload);
    benchmark::DoNotOptimize(encode_frame(seq++, 1, 191, message_id(m), payload, n, frame));
    benchmark::ClobberMemory();
  }
}

template <typename M>
void parse_message(benchmark::State& state, const M& m) {
  std::uint8_t payload[kMaxPayloadLength];
  std::uint8_t frame[kMaxFrameLength];
  const std::size_t len = encode_frame(0, 1, 1, message_id(m), payload, encode(m, payload), frame);
  FrameParser parser;
  M out;
  for (auto _ : state) {
    parser.parse(frame, len, [&](const Frame& f) { decode(f, &out); });
    benchmark::DoNotOptimize(out);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * len));
}

void BM_MavlinkEncodeOdometry(benchmark::State& s) { encode_message(s, sample_odometry()); }
void BM_MavlinkParseOdometry(benchmark::State& s) { parse_message(s, sample_odometry()); }
void BM_MavlinkEncodeSetAttitudeTarget(benchmark::State& s) {
  encode_message(s, sample_setpoint());
}
void BM_MavlinkParseSetAttitudeTarget(benchmark::State& s) { parse_message(s, sample_setpoint()); }
void BM_MavlinkEncodeHeartbeat(benchmark::State& s) { encode_message(s, Heartbeat{}); }
void BM_MavlinkParseHeartbeat(benchmark::State& s) { parse_message(s, Heartbeat{}); }

// The link's share of a fly tick: parse the ODOMETRY frame, convert to ENU, convert a command
// to SET_ATTITUDE_TARGET and frame it.
void BM_MavlinkFlyTickWithoutController(benchmark::State& state) {
  std::uint8_t payload[kMaxPayloadLength];
  std::uint8_t in[kMaxFrameLength];
  std::uint8_t out[kMaxFrameLength];
  const Odometry o = sample_odometry();
  const std::size_t len = encode_frame(0, 1, 1, kIdOdometry, payload, encode(o, payload), in);
  ThrottleMapSettings t;
  t.hover_throttle = 0.634;
  t.thrust_model_factor = 1.0;
  const ThrottleMap map(t, 33.55);
  FrameParser parser;
  VehicleState s;
  for (auto _ : state) {
    parser.parse(in, len, [&](const Frame& f) {
      Odometry m;
      decode(f, &m);
      state_from_odometry(m, 0.0, &s);
    });
    const SetAttitudeTarget sp = setpoint_from_command(AttitudeCommand{0.1, -0.2, 0.3, 30.0},
                                                       euler_from_quaternion(s.attitude).yaw_rad,
                                                       map, AttitudeSetpointStyle::kYawRateOnly);
    benchmark::DoNotOptimize(
        encode_frame(1, 1, 191, kIdSetAttitudeTarget, payload, encode(sp, payload), out));
  }
}

BENCHMARK(BM_MavlinkEncodeOdometry);
BENCHMARK(BM_MavlinkParseOdometry);
BENCHMARK(BM_MavlinkEncodeSetAttitudeTarget);
BENCHMARK(BM_MavlinkParseSetAttitudeTarget);
BENCHMARK(BM_MavlinkEncodeHeartbeat);
BENCHMARK(BM_MavlinkParseHeartbeat);
BENCHMARK(BM_MavlinkFlyTickWithoutController);

}  // namespace
}  // namespace mavmpc::mavlink
