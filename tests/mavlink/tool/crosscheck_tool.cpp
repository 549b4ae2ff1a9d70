// Test-only tool for tests/mavlink/node/crosscheck.mjs: encodes messages given as JSON into
// MAVLink v2 frames with mavmpc's codec, and decodes frames into JSON, so an independent
// implementation (node-mavlink) can check both directions field by field. Field names are
// MAVLink's (common.xml); 64-bit integers travel as decimal strings.
//   mavlink_crosscheck encode IN.json OUT.bin
//   mavlink_crosscheck decode IN.bin  OUT.json
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include "mavmpc/mavlink/codec.hpp"
#include "mavmpc/mavlink/messages.hpp"

using nlohmann::json;
namespace ml = mavmpc::mavlink;

namespace {

template <typename T>
struct is_char_array : std::false_type {};
template <std::size_t N>
struct is_char_array<std::array<char, N>> : std::true_type {};

// One table of (name, member) per message, used both ways.
template <typename T>
void field(json& j, const char* name, const T& v) {
  if constexpr (sizeof(T) == 8 && std::is_integral_v<T>) {
    j[name] = std::to_string(v);
  } else if constexpr (is_char_array<T>::value) {
    j[name] = std::string(v.data(), strnlen(v.data(), v.size()));
  } else {
    j[name] = v;
  }
}
template <typename T>
void field(const json& j, const char* name, T& v) {
  if constexpr (sizeof(T) == 8 && std::is_integral_v<T>) {
    if constexpr (std::is_unsigned_v<T>) {
      v = std::stoull(j.at(name).get<std::string>());
    } else {
      v = std::stoll(j.at(name).get<std::string>());
    }
  } else if constexpr (is_char_array<T>::value) {
    const std::string s = j.at(name).get<std::string>();
    v.fill('\0');
    std::copy_n(s.begin(), std::min(s.size(), v.size()), v.begin());
  } else {
    v = j.at(name).get<T>();
  }
}

}  // namespace

// The field table of one message, written once and used for both directions.
#define MAVMPC_FIELDS_OF(Type, BODY)                                \
  void to_json_fields(json& j, const ml::Type& m) {                 \
    auto f = [&](const char* n, const auto& v) { field(j, n, v); }; \
    BODY                                                            \
  }                                                                 \
  void from_json_fields(const json& j, ml::Type& m) {               \
    auto f = [&](const char* n, auto& v) { field(j, n, v); };       \
    BODY                                                            \
  }

MAVMPC_FIELDS_OF(Heartbeat, f("custom_mode", m.custom_mode); f("type", m.type);
                 f("autopilot", m.autopilot); f("base_mode", m.base_mode);
                 f("system_status", m.system_status); f("mavlink_version", m.mavlink_version);)
MAVMPC_FIELDS_OF(AttitudeQuaternion, f("time_boot_ms", m.time_boot_ms); f("q1", m.q1);
                 f("q2", m.q2); f("q3", m.q3); f("q4", m.q4); f("rollspeed", m.rollspeed);
                 f("pitchspeed", m.pitchspeed); f("yawspeed", m.yawspeed);
                 f("repr_offset_q", m.repr_offset_q);)
MAVMPC_FIELDS_OF(LocalPositionNed, f("time_boot_ms", m.time_boot_ms); f("x", m.x); f("y", m.y);
                 f("z", m.z); f("vx", m.vx); f("vy", m.vy); f("vz", m.vz);)
MAVMPC_FIELDS_OF(CommandLong, f("param1", m.param[0]); f("param2", m.param[1]);
                 f("param3", m.param[2]); f("param4", m.param[3]); f("param5", m.param[4]);
                 f("param6", m.param[5]); f("param7", m.param[6]); f("command", m.command);
                 f("target_system", m.target_system); f("target_component", m.target_component);
                 f("confirmation", m.confirmation);)
MAVMPC_FIELDS_OF(CommandAck, f("command", m.command); f("result", m.result);
                 f("progress", m.progress); f("result_param2", m.result_param2);
                 f("target_system", m.target_system); f("target_component", m.target_component);)
MAVMPC_FIELDS_OF(SetAttitudeTarget, f("time_boot_ms", m.time_boot_ms); f("q", m.q);
                 f("body_roll_rate", m.body_roll_rate); f("body_pitch_rate", m.body_pitch_rate);
                 f("body_yaw_rate", m.body_yaw_rate); f("thrust", m.thrust);
                 f("target_system", m.target_system); f("target_component", m.target_component);
                 f("type_mask", m.type_mask); f("thrust_body", m.thrust_body);)
MAVMPC_FIELDS_OF(Timesync, f("tc1", m.tc1); f("ts1", m.ts1); f("target_system", m.target_system);
                 f("target_component", m.target_component);)
MAVMPC_FIELDS_OF(Statustext, f("severity", m.severity); f("text", m.text); f("id", m.id);
                 f("chunk_seq", m.chunk_seq);)
MAVMPC_FIELDS_OF(ParamRequestRead, f("param_index", m.param_index);
                 f("target_system", m.target_system); f("target_component", m.target_component);
                 f("param_id", m.param_id);)
MAVMPC_FIELDS_OF(ParamValue, f("param_value", m.param_value); f("param_count", m.param_count);
                 f("param_index", m.param_index); f("param_id", m.param_id);
                 f("param_type", m.param_type);)
MAVMPC_FIELDS_OF(AttitudeTarget, f("time_boot_ms", m.time_boot_ms); f("q", m.q);
                 f("body_roll_rate", m.body_roll_rate); f("body_pitch_rate", m.body_pitch_rate);
                 f("body_yaw_rate", m.body_yaw_rate); f("thrust", m.thrust);
                 f("type_mask", m.type_mask);)
MAVMPC_FIELDS_OF(SetPositionTargetLocalNed, f("time_boot_ms", m.time_boot_ms); f("x", m.x);
                 f("y", m.y); f("z", m.z); f("vx", m.vx); f("vy", m.vy); f("vz", m.vz);
                 f("afx", m.afx); f("afy", m.afy); f("afz", m.afz); f("yaw", m.yaw);
                 f("yaw_rate", m.yaw_rate); f("type_mask", m.type_mask);
                 f("target_system", m.target_system); f("target_component", m.target_component);
                 f("coordinate_frame", m.coordinate_frame);)
MAVMPC_FIELDS_OF(ExtendedSysState, f("vtol_state", m.vtol_state);
                 f("landed_state", m.landed_state);)
MAVMPC_FIELDS_OF(Odometry, f("time_usec", m.time_usec); f("x", m.x); f("y", m.y); f("z", m.z);
                 f("q", m.q); f("vx", m.vx); f("vy", m.vy); f("vz", m.vz);
                 f("rollspeed", m.rollspeed); f("pitchspeed", m.pitchspeed);
                 f("yawspeed", m.yawspeed); f("pose_covariance", m.pose_covariance);
                 f("velocity_covariance", m.velocity_covariance); f("frame_id", m.frame_id);
                 f("child_frame_id", m.child_frame_id); f("reset_counter", m.reset_counter);
                 f("estimator_type", m.estimator_type); f("quality", m.quality);)

namespace {

template <typename M>
std::size_t encode_json(const json& fields_json, std::uint8_t* payload) {
  M m;
  from_json_fields(fields_json, m);
  return ml::encode(m, payload);
}

template <typename M>
json decode_json(const ml::Frame& f) {
  M m;
  ml::decode(f, &m);
  json j;
  to_json_fields(j, m);
  return j;
}

std::size_t encode_any(std::uint32_t id, const json& j, std::uint8_t* payload) {
  switch (id) {
    case ml::kIdHeartbeat:
      return encode_json<ml::Heartbeat>(j, payload);
    case ml::kIdAttitudeQuaternion:
      return encode_json<ml::AttitudeQuaternion>(j, payload);
    case ml::kIdLocalPositionNed:
      return encode_json<ml::LocalPositionNed>(j, payload);
    case ml::kIdCommandLong:
      return encode_json<ml::CommandLong>(j, payload);
    case ml::kIdCommandAck:
      return encode_json<ml::CommandAck>(j, payload);
    case ml::kIdSetAttitudeTarget:
      return encode_json<ml::SetAttitudeTarget>(j, payload);
    case ml::kIdTimesync:
      return encode_json<ml::Timesync>(j, payload);
    case ml::kIdStatustext:
      return encode_json<ml::Statustext>(j, payload);
    case ml::kIdOdometry:
      return encode_json<ml::Odometry>(j, payload);
    case ml::kIdExtendedSysState:
      return encode_json<ml::ExtendedSysState>(j, payload);
    case ml::kIdSetPositionTargetLocalNed:
      return encode_json<ml::SetPositionTargetLocalNed>(j, payload);
    case ml::kIdAttitudeTarget:
      return encode_json<ml::AttitudeTarget>(j, payload);
    case ml::kIdParamValue:
      return encode_json<ml::ParamValue>(j, payload);
    case ml::kIdParamRequestRead:
      return encode_json<ml::ParamRequestRead>(j, payload);
    default:
      return 0;
  }
}

json decode_any(const ml::Frame& f) {
  switch (f.message_id) {
    case ml::kIdHeartbeat:
      return decode_json<ml::Heartbeat>(f);
    case ml::kIdAttitudeQuaternion:
      return decode_json<ml::AttitudeQuaternion>(f);
    case ml::kIdLocalPositionNed:
      return decode_json<ml::LocalPositionNed>(f);
    case ml::kIdCommandLong:
      return decode_json<ml::CommandLong>(f);
    case ml::kIdCommandAck:
      return decode_json<ml::CommandAck>(f);
    case ml::kIdSetAttitudeTarget:
      return decode_json<ml::SetAttitudeTarget>(f);
    case ml::kIdTimesync:
      return decode_json<ml::Timesync>(f);
    case ml::kIdStatustext:
      return decode_json<ml::Statustext>(f);
    case ml::kIdOdometry:
      return decode_json<ml::Odometry>(f);
    case ml::kIdExtendedSysState:
      return decode_json<ml::ExtendedSysState>(f);
    case ml::kIdSetPositionTargetLocalNed:
      return decode_json<ml::SetPositionTargetLocalNed>(f);
    case ml::kIdAttitudeTarget:
      return decode_json<ml::AttitudeTarget>(f);
    case ml::kIdParamValue:
      return decode_json<ml::ParamValue>(f);
    case ml::kIdParamRequestRead:
      return decode_json<ml::ParamRequestRead>(f);
    default:
      return json();
  }
}

int encode_file(const std::string& in, const std::string& out) {
  std::ifstream f(in);
  const json doc = json::parse(f);
  std::ofstream o(out, std::ios::binary);
  for (const json& m : doc.at("messages")) {
    std::uint8_t payload[ml::kMaxPayloadLength];
    std::uint8_t frame[ml::kMaxFrameLength];
    const auto id = m.at("id").get<std::uint32_t>();
    const std::size_t n = encode_any(id, m.at("fields"), payload);
    const std::size_t len = ml::encode_frame(
        m.at("sequence").get<std::uint8_t>(), m.at("system_id").get<std::uint8_t>(),
        m.at("component_id").get<std::uint8_t>(), id, payload, n, frame);
    if (len == 0) {
      std::fprintf(stderr, "cannot encode message id %u\n", id);
      return 1;
    }
    o.write(reinterpret_cast<const char*>(frame), static_cast<std::streamsize>(len));
  }
  return o ? 0 : 1;
}

int decode_file(const std::string& in, const std::string& out) {
  std::ifstream f(in, std::ios::binary);
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(f),
                                        std::istreambuf_iterator<char>()};
  ml::FrameParser parser;
  json messages = json::array();
  parser.parse(bytes.data(), bytes.size(), [&](const ml::Frame& fr) {
    messages.push_back({{"id", fr.message_id},
                        {"sequence", fr.sequence},
                        {"system_id", fr.system_id},
                        {"component_id", fr.component_id},
                        {"fields", decode_any(fr)}});
  });
  const ml::ParserStats& s = parser.stats();
  json doc = {{"messages", messages},
              {"crc_errors", s.crc_errors},
              {"unknown", s.unknown_messages},
              {"garbage_bytes", s.garbage_bytes}};
  std::ofstream o(out);
  o << doc.dump(1) << "\n";
  return o ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s encode IN.json OUT.bin | decode IN.bin OUT.json\n", argv[0]);
    return 2;
  }
  const std::string mode = argv[1];
  try {
    if (mode == "encode") return encode_file(argv[2], argv[3]);
    if (mode == "decode") return decode_file(argv[2], argv[3]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mavlink_crosscheck: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "unknown mode '%s'\n", mode.c_str());
  return 2;
}
