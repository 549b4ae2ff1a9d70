// The MAVLink v2 codec: CRC, CRC_EXTRA from the message definitions, framing, truncation and
// zero-extension, and a parser that survives anything. The seed frames under
// fuzz/seeds/mavlink_stream/ were written by an independent encoder (a Python script with its
// own CRC and struct packing), so decoding them checks our field order and offsets; the Node
// harness (tests/mavlink/node/) checks against node-mavlink.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "mavmpc/mavlink/codec.hpp"
#include "mavmpc/mavlink/messages.hpp"
#include "support/allocation_counter.hpp"

namespace mavmpc::mavlink {
namespace {

std::vector<std::uint8_t> read_seed(const std::string& name) {
  std::ifstream f(std::string(MAVMPC_SOURCE_DIR) + "/fuzz/seeds/mavlink_stream/" + name,
                  std::ios::binary);
  EXPECT_TRUE(f) << name;
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

std::vector<Frame> parse_all(const std::vector<std::uint8_t>& bytes, FrameParser* parser) {
  std::vector<Frame> frames;
  parser->parse(bytes.data(), bytes.size(), [&](const Frame& f) { frames.push_back(f); });
  return frames;
}

template <typename M>
std::vector<std::uint8_t> frame_of(const M& m, std::uint8_t seq = 0, std::uint8_t sys = 1,
                                   std::uint8_t comp = 1) {
  std::uint8_t payload[kMaxPayloadLength];
  const std::size_t n = encode(m, payload);
  std::vector<std::uint8_t> out(kMaxFrameLength);
  out.resize(encode_frame(seq, sys, comp, message_id(m), payload, n, out.data()));
  return out;
}

TEST(MavlinkCrc, MatchesTheCrc16Mcrf4xxCheckValue) {
  // The catalogue check value of CRC-16/MCRF4XX over "123456789".
  const char* text = "123456789";
  EXPECT_EQ(crc_calculate(reinterpret_cast<const std::uint8_t*>(text), 9), 0x6F91);
}

// CRC_EXTRA as MAVLink's generator computes it: the CRC of "NAME " and of "type name " for each
// base field in wire order (arrays add their length as one byte), folded to 8 bits. The field
// lists are transcribed from common.xml / minimal.xml (wire order: sorted by type size).
std::uint8_t crc_extra_of(const std::string& name,
                          const std::vector<std::pair<std::string, int>>& fields) {
  std::string s = name + " ";
  std::uint16_t crc = crc_calculate(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
  for (const auto& [field, array] : fields) {
    const std::string t = field + " ";
    // "type name" is split at the first space: both words and a space each.
    crc = crc_calculate(reinterpret_cast<const std::uint8_t*>(t.data()), t.size(), crc);
    if (array > 0) crc = crc_accumulate(static_cast<std::uint8_t>(array), crc);
  }
  return static_cast<std::uint8_t>((crc & 0xFF) ^ (crc >> 8));
}

TEST(MavlinkMessages, CrcExtraFollowsFromTheDefinitions) {
  const std::vector<std::pair<std::string, std::vector<std::pair<std::string, int>>>> defs = {
      {"HEARTBEAT",
       {{"uint32_t custom_mode", 0},
        {"uint8_t type", 0},
        {"uint8_t autopilot", 0},
        {"uint8_t base_mode", 0},
        {"uint8_t system_status", 0},
        {"uint8_t mavlink_version", 0}}},
      {"PARAM_REQUEST_READ",
       {{"int16_t param_index", 0},
        {"uint8_t target_system", 0},
        {"uint8_t target_component", 0},
        {"char param_id", 16}}},
      {"PARAM_VALUE",
       {{"float param_value", 0},
        {"uint16_t param_count", 0},
        {"uint16_t param_index", 0},
        {"char param_id", 16},
        {"uint8_t param_type", 0}}},
      {"ATTITUDE_QUATERNION",
       {{"uint32_t time_boot_ms", 0},
        {"float q1", 0},
        {"float q2", 0},
        {"float q3", 0},
        {"float q4", 0},
        {"float rollspeed", 0},
        {"float pitchspeed", 0},
        {"float yawspeed", 0}}},
      {"LOCAL_POSITION_NED",
       {{"uint32_t time_boot_ms", 0},
        {"float x", 0},
        {"float y", 0},
        {"float z", 0},
        {"float vx", 0},
        {"float vy", 0},
        {"float vz", 0}}},
      {"COMMAND_LONG",
       {{"float param1", 0},
        {"float param2", 0},
        {"float param3", 0},
        {"float param4", 0},
        {"float param5", 0},
        {"float param6", 0},
        {"float param7", 0},
        {"uint16_t command", 0},
        {"uint8_t target_system", 0},
        {"uint8_t target_component", 0},
        {"uint8_t confirmation", 0}}},
      {"COMMAND_ACK", {{"uint16_t command", 0}, {"uint8_t result", 0}}},
      {"SET_ATTITUDE_TARGET",
       {{"uint32_t time_boot_ms", 0},
        {"float q", 4},
        {"float body_roll_rate", 0},
        {"float body_pitch_rate", 0},
        {"float body_yaw_rate", 0},
        {"float thrust", 0},
        {"uint8_t target_system", 0},
        {"uint8_t target_component", 0},
        {"uint8_t type_mask", 0}}},
      {"ATTITUDE_TARGET",
       {{"uint32_t time_boot_ms", 0},
        {"float q", 4},
        {"float body_roll_rate", 0},
        {"float body_pitch_rate", 0},
        {"float body_yaw_rate", 0},
        {"float thrust", 0},
        {"uint8_t type_mask", 0}}},
      {"SET_POSITION_TARGET_LOCAL_NED",
       {{"uint32_t time_boot_ms", 0},
        {"float x", 0},
        {"float y", 0},
        {"float z", 0},
        {"float vx", 0},
        {"float vy", 0},
        {"float vz", 0},
        {"float afx", 0},
        {"float afy", 0},
        {"float afz", 0},
        {"float yaw", 0},
        {"float yaw_rate", 0},
        {"uint16_t type_mask", 0},
        {"uint8_t target_system", 0},
        {"uint8_t target_component", 0},
        {"uint8_t coordinate_frame", 0}}},
      {"TIMESYNC", {{"int64_t tc1", 0}, {"int64_t ts1", 0}}},
      {"STATUSTEXT", {{"uint8_t severity", 0}, {"char text", 50}}},
      {"EXTENDED_SYS_STATE", {{"uint8_t vtol_state", 0}, {"uint8_t landed_state", 0}}},
      {"ODOMETRY",
       {{"uint64_t time_usec", 0},
        {"float x", 0},
        {"float y", 0},
        {"float z", 0},
        {"float q", 4},
        {"float vx", 0},
        {"float vy", 0},
        {"float vz", 0},
        {"float rollspeed", 0},
        {"float pitchspeed", 0},
        {"float yawspeed", 0},
        {"float pose_covariance", 21},
        {"float velocity_covariance", 21},
        {"uint8_t frame_id", 0},
        {"uint8_t child_frame_id", 0}}},
  };
  ASSERT_EQ(defs.size(), std::size(kKnownMessages));
  for (std::size_t i = 0; i < defs.size(); ++i) {
    EXPECT_STREQ(kKnownMessages[i].name, defs[i].first.c_str());
    EXPECT_EQ(kKnownMessages[i].crc_extra, crc_extra_of(defs[i].first, defs[i].second))
        << defs[i].first;
  }
}

TEST(MavlinkMessages, PayloadLengthsMatchTheDefinitions) {
  std::uint8_t buf[kMaxPayloadLength];
  EXPECT_EQ(encode(Heartbeat{}, buf), find_message_info(kIdHeartbeat)->max_length);
  EXPECT_EQ(encode(AttitudeQuaternion{}, buf), 48u);
  EXPECT_EQ(encode(LocalPositionNed{}, buf), 28u);
  EXPECT_EQ(encode(CommandLong{}, buf), 33u);
  EXPECT_EQ(encode(CommandAck{}, buf), 10u);
  EXPECT_EQ(encode(SetAttitudeTarget{}, buf), 51u);
  EXPECT_EQ(encode(Timesync{}, buf), 18u);
  EXPECT_EQ(encode(Statustext{}, buf), 54u);
  EXPECT_EQ(encode(Odometry{}, buf), 233u);
  EXPECT_EQ(find_message_info(kIdOdometry)->min_length, 230u);
  EXPECT_EQ(find_message_info(12345), nullptr);
}

TEST(MavlinkCodec, HeartbeatFrameIsByteExact) {
  // The independent encoder's frame of HEARTBEAT {custom_mode 6<<16, type 13, autopilot 12,
  // base_mode 129, system_status 4, version 3}, seq 0, system 1, component 1.
  Heartbeat hb;
  hb.custom_mode = 6u << 16;
  hb.type = 13;
  hb.autopilot = 12;
  hb.base_mode = 129;
  hb.system_status = 4;
  EXPECT_EQ(frame_of(hb), read_seed("heartbeat.bin"));
}

TEST(MavlinkCodec, DecodesTheIndependentEncodersFrames) {
  FrameParser p;
  auto frames = parse_all(read_seed("odometry.bin"), &p);
  ASSERT_EQ(frames.size(), 1u);
  Odometry o;
  decode(frames[0], &o);
  EXPECT_EQ(o.time_usec, 123456789u);
  EXPECT_FLOAT_EQ(o.x, 1.0f);
  EXPECT_FLOAT_EQ(o.y, 2.0f);
  EXPECT_FLOAT_EQ(o.z, -3.0f);
  EXPECT_FLOAT_EQ(o.q[0], 1.0f);
  EXPECT_FLOAT_EQ(o.vx, 0.1f);
  EXPECT_FLOAT_EQ(o.vz, 0.3f);
  EXPECT_FLOAT_EQ(o.rollspeed, 0.01f);
  EXPECT_FLOAT_EQ(o.yawspeed, 0.03f);
  EXPECT_TRUE(std::isnan(o.pose_covariance[0]));
  EXPECT_TRUE(std::isnan(o.velocity_covariance[0]));
  EXPECT_EQ(o.frame_id, kFrameLocalNed);
  EXPECT_EQ(o.child_frame_id, kFrameBodyFrd);
  EXPECT_EQ(frames[0].sequence, 1);

  frames = parse_all(read_seed("set_attitude_target.bin"), &p);
  ASSERT_EQ(frames.size(), 1u);
  SetAttitudeTarget s;
  decode(frames[0], &s);
  EXPECT_EQ(s.time_boot_ms, 1000u);
  EXPECT_FLOAT_EQ(s.q[0], 0.99f);
  EXPECT_FLOAT_EQ(s.q[3], 0.1f);
  EXPECT_FLOAT_EQ(s.body_yaw_rate, -0.2f);
  EXPECT_FLOAT_EQ(s.thrust, 0.6f);
  EXPECT_EQ(s.target_system, 1);
  EXPECT_EQ(s.target_component, 1);
  EXPECT_EQ(s.type_mask, 3);
  EXPECT_EQ(frames[0].component_id, 191);

  frames = parse_all(read_seed("command_long.bin"), &p);
  ASSERT_EQ(frames.size(), 1u);
  CommandLong c;
  decode(frames[0], &c);
  EXPECT_EQ(c.command, kCmdSetMessageInterval);
  EXPECT_FLOAT_EQ(c.param[0], 331.0f);
  EXPECT_FLOAT_EQ(c.param[1], 10000.0f);

  frames = parse_all(read_seed("statustext.bin"), &p);
  ASSERT_EQ(frames.size(), 1u);
  Statustext t;
  decode(frames[0], &t);
  EXPECT_STREQ(t.text.data(), "mavmpc seed statustext");
  EXPECT_EQ(p.stats().crc_errors, 0u);
}

TEST(MavlinkCodec, TruncatesTrailingZerosAndZeroExtendsOnReceive) {
  SetAttitudeTarget s;  // extension thrust_body and the last fields are zero
  s.q = {1, 0, 0, 0};
  s.thrust = 0.5f;
  const auto bytes = frame_of(s);
  // Payload: up to thrust (36 bytes); the targets, the mask and thrust_body are zero.
  EXPECT_EQ(bytes[1], 36);
  EXPECT_EQ(bytes.size(), kHeaderLength + 36 + kChecksumLength);
  FrameParser p;
  const auto frames = parse_all(bytes, &p);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].payload_length, 36);
  SetAttitudeTarget back;
  back.type_mask = 99;
  back.thrust_body = {7, 7, 7};
  decode(frames[0], &back);
  EXPECT_EQ(back.type_mask, 0);
  EXPECT_EQ(back.thrust_body[2], 0.0f);
  EXPECT_FLOAT_EQ(back.thrust, 0.5f);
  // An all-zero payload keeps one byte.
  EXPECT_EQ(frame_of(CommandAck{})[1], 1);
}

TEST(MavlinkCodec, EveryMessageRoundTrips) {
  Odometry o;
  o.time_usec = 0x0123456789ABCDEFull;
  o.x = -1.5f;
  o.q = {0.5f, 0.5f, -0.5f, 0.5f};
  o.velocity_covariance[20] = 3.25f;
  o.quality = -1;
  FrameParser p;
  auto frames = parse_all(frame_of(o, 200, 42, 7), &p);
  ASSERT_EQ(frames.size(), 1u);
  Odometry ob;
  decode(frames[0], &ob);
  EXPECT_EQ(ob.time_usec, o.time_usec);
  EXPECT_EQ(ob.x, o.x);
  EXPECT_EQ(ob.q, o.q);
  EXPECT_EQ(ob.velocity_covariance[20], 3.25f);
  EXPECT_EQ(ob.quality, -1);
  EXPECT_EQ(frames[0].sequence, 200);
  EXPECT_EQ(frames[0].system_id, 42);
  EXPECT_EQ(frames[0].component_id, 7);

  Timesync ts{-5, 1234567890123ll, 3, 4};
  frames = parse_all(frame_of(ts), &p);
  ASSERT_EQ(frames.size(), 1u);
  Timesync tb;
  decode(frames[0], &tb);
  EXPECT_EQ(tb.tc1, -5);
  EXPECT_EQ(tb.ts1, 1234567890123ll);
  EXPECT_EQ(tb.target_component, 4);

  CommandAck a{400, kResultDenied, 50, -7, 9, 191};
  frames = parse_all(frame_of(a), &p);
  ASSERT_EQ(frames.size(), 1u);
  CommandAck ab;
  decode(frames[0], &ab);
  EXPECT_EQ(ab.command, 400);
  EXPECT_EQ(ab.result, kResultDenied);
  EXPECT_EQ(ab.result_param2, -7);
  EXPECT_EQ(ab.target_component, 191);
}

TEST(MavlinkParser, SameFramesWhereverTheStreamIsSplit) {
  const std::vector<std::uint8_t> stream = read_seed("stream_with_garbage.bin");
  FrameParser whole_parser;
  const auto whole = parse_all(stream, &whole_parser);
  ASSERT_EQ(whole.size(), 9u);  // all nine messages, garbage between them skipped
  for (std::size_t cut = 0; cut <= stream.size(); ++cut) {
    FrameParser p;
    std::vector<Frame> got;
    p.parse(stream.data(), cut, [&](const Frame& f) { got.push_back(f); });
    p.parse(stream.data() + cut, stream.size() - cut, [&](const Frame& f) { got.push_back(f); });
    ASSERT_EQ(got.size(), whole.size()) << "cut at " << cut;
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].message_id, whole[i].message_id);
      EXPECT_EQ(got[i].payload, whole[i].payload);
    }
  }
  // Byte by byte too.
  FrameParser p;
  int n = 0;
  for (std::uint8_t b : stream) p.parse(&b, 1, [&](const Frame&) { ++n; });
  EXPECT_EQ(n, 9);
}

TEST(MavlinkParser, BadChecksumIsCountedAndTheNextFrameFound) {
  auto bad = frame_of(Heartbeat{});
  bad[bad.size() - 1] ^= 0x55;
  const auto good = frame_of(LocalPositionNed{});
  std::vector<std::uint8_t> stream = bad;
  stream.insert(stream.end(), good.begin(), good.end());
  FrameParser p;
  const auto frames = parse_all(stream, &p);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].message_id, kIdLocalPositionNed);
  EXPECT_EQ(p.stats().crc_errors, 1u);
}

TEST(MavlinkParser, FindsAFrameInsideABogusFramesLength) {
  // A start marker with a header claiming 200 bytes swallows a real frame; the checksum fails and
  // the parser re-scans the swallowed bytes, where it finds the real frame.
  const auto good = frame_of(Heartbeat{});
  std::vector<std::uint8_t> stream = {kStxV2, 200, 0, 0, 0, 1, 1, 0, 0, 0};  // a HEARTBEAT id
  stream.insert(stream.end(), good.begin(), good.end());
  stream.resize(stream.size() + 250, 0xAB);  // enough bytes to complete the bogus frame
  FrameParser p;
  const auto frames = parse_all(stream, &p);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].message_id, kIdHeartbeat);
  EXPECT_EQ(p.stats().bad_length, 1u);  // HEARTBEAT has 9 bytes at most, not 200
}

TEST(MavlinkParser, UnknownSignedAndBadFlagsAreSkippedAndCounted) {
  FrameParser p;
  auto frames = parse_all(read_seed("stream_signed_and_unknown.bin"), &p);
  ASSERT_EQ(frames.size(), 1u);  // only the trailing ODOMETRY
  EXPECT_EQ(frames[0].message_id, kIdOdometry);
  EXPECT_EQ(p.stats().signed_rejected, 1u);
  EXPECT_EQ(p.stats().unknown_messages, 1u);
  const std::vector<std::uint8_t> flags = {kStxV2, 1, 0x80, 0, 0, 1, 1, 0, 0, 0, 0, 0, 0};
  frames = parse_all(flags, &p);
  EXPECT_TRUE(frames.empty());
  EXPECT_EQ(p.stats().bad_incompat_flags, 1u);
}

TEST(MavlinkParser, TruncatedFrameThenAGoodOne) {
  // The cut ODOMETRY frame still expects 242 bytes: the good frame after it is found once enough
  // bytes have come to complete (and fail) the cut one, and not lost.
  FrameParser p;
  std::vector<std::uint8_t> stream = read_seed("stream_truncated.bin");
  EXPECT_TRUE(parse_all(stream, &p).empty());
  const std::vector<std::uint8_t> more(100, 0x00);
  const auto frames = parse_all(more, &p);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].message_id, kIdSetAttitudeTarget);
  EXPECT_EQ(p.stats().crc_errors, 1u);
}

TEST(MavlinkParser, SurvivesRandomBytesWithoutAllocating) {
  std::mt19937 rng(3);
  std::vector<std::uint8_t> noise(1 << 20);
  for (auto& b : noise) b = static_cast<std::uint8_t>(rng());
  // Salt the noise with start markers and real headers so the parser works hard.
  for (std::size_t i = 0; i + 10 < noise.size(); i += 97) {
    noise[i] = kStxV2;
    noise[i + 2] = 0;  // valid flags, so the length and checksum checks run
    noise[i + 7] = static_cast<std::uint8_t>(kIdOdometry & 0xFF);
    noise[i + 8] = static_cast<std::uint8_t>(kIdOdometry >> 8);
    noise[i + 9] = 0;
  }
  FrameParser p;
  long frames = 0;
  test::AllocationScope scope;
  p.parse(noise.data(), noise.size(), [&](const Frame&) { ++frames; });
  EXPECT_EQ(scope.count(), 0);
  // A 16-bit checksum passes about one random candidate in 65536: a rare false frame of a known
  // id and length is possible, and harmless to the decoders (the fuzzer checks that).
  EXPECT_LE(frames, 2);
  const ParserStats& s = p.stats();
  EXPECT_GT(s.crc_errors, 5000u);
  EXPECT_GT(s.crc_errors + s.bad_length + s.unknown_messages + s.bad_incompat_flags, 10000u);
}

TEST(MavlinkCodec, EncodeAndParseAllocateNothing) {
  Odometry o;
  std::uint8_t payload[kMaxPayloadLength];
  std::uint8_t frame[kMaxFrameLength];
  FrameParser p;
  test::AllocationScope scope;
  for (int i = 0; i < 100; ++i) {
    o.time_usec = static_cast<std::uint64_t>(i);
    const std::size_t n = encode(o, payload);
    const std::size_t len =
        encode_frame(static_cast<std::uint8_t>(i), 1, 1, kIdOdometry, payload, n, frame);
    Odometry back;
    p.parse(frame, len, [&](const Frame& f) { decode(f, &back); });
  }
  EXPECT_EQ(scope.count(), 0);
  EXPECT_EQ(p.stats().frames_ok, 100u);
}

TEST(MavlinkCodec, RefusesUnknownIdsAndOverlongPayloads) {
  std::uint8_t payload[kMaxPayloadLength] = {1};
  std::uint8_t frame[kMaxFrameLength];
  EXPECT_EQ(encode_frame(0, 1, 1, 9999, payload, 5, frame), 0u);
  EXPECT_EQ(encode_frame(0, 1, 1, kIdHeartbeat, payload, 10, frame), 0u);
}

}  // namespace
}  // namespace mavmpc::mavlink
