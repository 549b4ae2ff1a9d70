#include "fuzz_entry.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>
#include <typeinfo>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "mavmpc/mavlink/codec.hpp"
#include "mavmpc/mavlink/messages.hpp"
#include "mavmpc/model/vehicle_params.hpp"
#include "mavmpc/sysid/attitude_log.hpp"
#include "mavmpc/sysid/autopilot_log.hpp"
#include "mavmpc/sysid/dataflash_log.hpp"
#include "mavmpc/sysid/ulog_log.hpp"
#include "mavmpc/trajectory/csv_trajectory.hpp"

namespace mavmpc::fuzz {
namespace {

bool finite(const Vec3& v) { return v.allFinite(); }

// Empty if every field of the reference is finite, else which one is not.
std::string check_reference(const ReferencePoint& r, double t) {
  std::ostringstream why;
  if (!finite(r.position_m)) why << "position";
  if (!finite(r.velocity_mps)) why << " velocity";
  if (!finite(r.acceleration_mps2)) why << " acceleration";
  if (!std::isfinite(r.yaw_rad)) why << " yaw";
  if (!std::isfinite(r.yaw_rate_radps)) why << " yaw_rate";
  if (why.str().empty()) return "";
  return "the loaded trajectory samples to a non-finite " + why.str() +
         " at t = " + format_number(t);
}

// Samples the trajectory at its start, its end and a fixed number of times in between (and
// beyond its end); every sample must be finite. Bounded work whatever the trajectory.
std::string check_trajectory(const Trajectory& traj, double t_first, double t_last) {
  if (!std::isfinite(t_first)) return "trajectory start time is not finite";
  if (!(t_last >= t_first)) return "trajectory ends before it starts";
  constexpr int kSamples = 64;
  for (int k = -1; k <= kSamples + 1; ++k) {
    const double t = t_first + (t_last - t_first) * (static_cast<double>(k) / kSamples);
    if (!std::isfinite(t)) continue;  // an endless trajectory: t_last is infinite
    const std::string p = check_reference(traj.sample(t), t);
    if (!p.empty()) return p;
  }
  return "";
}

std::string check_vehicle(const VehicleParams& v) {
  try {
    v.validate("reloaded vehicle");
  } catch (const ConfigError& e) {
    return std::string("the loaded vehicle does not pass its own validation: ") + e.what();
  }
  if (!std::isfinite(v.hover_thrust_n()) || !std::isfinite(v.max_rotor_thrust_n())) {
    return "the loaded vehicle has a non-finite hover or rotor thrust";
  }
  if (!v.inertia_kgm2.inverse().allFinite())
    return "the loaded vehicle's inertia is not invertible";
  for (const RotorSpec& r : v.rotors) {
    if (!finite(r.position_m)) return "the loaded vehicle has a non-finite rotor position";
  }
  return "";
}

std::string check_scenario(const Scenario& s) {
  try {
    s.validate();
  } catch (const ConfigError& e) {
    return std::string("the loaded scenario does not pass its own validation: ") + e.what();
  }
  const std::string v = check_vehicle(s.vehicle);
  if (!v.empty()) return v;
  // A run of the scenario logs every control tick: the count must be within the documented bound.
  const double ticks = s.duration_s * s.control_rate_hz;
  if (!(ticks >= 1.0 && ticks <= kMaxScenarioControlTicks)) {
    return "the loaded scenario has " + format_number(ticks) + " control ticks";
  }
  return check_trajectory(*s.trajectory, 0.0, std::min(s.duration_s, s.trajectory->duration_s()));
}

std::string check_log(const AttitudeLog& log) {
  try {
    log.validate();
  } catch (const ConfigError& e) {
    return std::string("the loaded log does not pass its own validation: ") + e.what();
  }
  return "";
}

// Decodes a frame into its message type (each decoder must cope with any payload).
void decode_any(const mavlink::Frame& f) {
  using namespace mavlink;
  switch (f.message_id) {
    case kIdHeartbeat: {
      Heartbeat m;
      decode(f, &m);
      break;
    }
    case kIdAttitudeQuaternion: {
      AttitudeQuaternion m;
      decode(f, &m);
      break;
    }
    case kIdLocalPositionNed: {
      LocalPositionNed m;
      decode(f, &m);
      break;
    }
    case kIdCommandLong: {
      CommandLong m;
      decode(f, &m);
      break;
    }
    case kIdCommandAck: {
      CommandAck m;
      decode(f, &m);
      break;
    }
    case kIdSetAttitudeTarget: {
      SetAttitudeTarget m;
      decode(f, &m);
      break;
    }
    case kIdTimesync: {
      Timesync m;
      decode(f, &m);
      break;
    }
    case kIdStatustext: {
      Statustext m;
      decode(f, &m);
      break;
    }
    case kIdOdometry: {
      Odometry m;
      decode(f, &m);
      break;
    }
    case kIdParamRequestRead: {
      ParamRequestRead m;
      decode(f, &m);
      break;
    }
    case kIdParamValue: {
      ParamValue m;
      decode(f, &m);
      break;
    }
    case kIdAttitudeTarget: {
      AttitudeTarget m;
      decode(f, &m);
      break;
    }
    case kIdSetPositionTargetLocalNed: {
      SetPositionTargetLocalNed m;
      decode(f, &m);
      break;
    }
    case kIdExtendedSysState: {
      ExtendedSysState m;
      decode(f, &m);
      break;
    }
    default:
      break;
  }
}

bool same_frame(const mavlink::Frame& a, const mavlink::Frame& b) {
  return a.sequence == b.sequence && a.system_id == b.system_id &&
         a.component_id == b.component_id && a.message_id == b.message_id && a.payload == b.payload;
}

std::string check_mavlink_stream(const std::string& text) {
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(text.data());
  std::vector<mavlink::Frame> whole;
  mavlink::FrameParser parser;
  parser.parse(bytes, text.size(), [&](const mavlink::Frame& f) { whole.push_back(f); });
  for (const mavlink::Frame& f : whole) {
    const mavlink::MessageInfo* info = mavlink::find_message_info(f.message_id);
    if (info == nullptr)
      return "the parser returned a frame of unknown id " + std::to_string(f.message_id);
    if (f.payload_length > info->max_length) return "the parser returned an over-long payload";
    decode_any(f);
    // Re-encoding gives a frame that parses back to the same frame.
    std::uint8_t out[mavlink::kMaxFrameLength];
    const std::size_t n =
        mavlink::encode_frame(f.sequence, f.system_id, f.component_id, f.message_id,
                              f.payload.data(), info->max_length, out);
    if (n == 0) return "a parsed frame does not re-encode";
    mavlink::FrameParser again;
    int count = 0;
    bool same = false;
    again.parse(out, n, [&](const mavlink::Frame& g) {
      ++count;
      same = same_frame(f, g);
    });
    if (count != 1 || !same) return "a parsed frame does not survive re-encoding";
  }
  // The same frames whatever the chunking: split into pieces of varying size.
  std::vector<mavlink::Frame> chunked;
  mavlink::FrameParser split;
  std::size_t at = 0;
  for (std::size_t piece = 1; at < text.size(); piece = piece % 7 + 1) {
    const std::size_t n = std::min(piece, text.size() - at);
    split.parse(bytes + at, n, [&](const mavlink::Frame& f) { chunked.push_back(f); });
    at += n;
  }
  if (chunked.size() != whole.size()) return "chunking changed the number of frames";
  for (std::size_t i = 0; i < whole.size(); ++i) {
    if (!same_frame(whole[i], chunked[i])) return "chunking changed a frame";
  }
  return "";
}

// Reads every column of every record: the reader must cope with any record its scan accepted.
std::string check_dataflash(const std::string& text, const std::string& source) {
  const DataflashLog log(text, source);
  std::size_t records = 0;
  double sink = 0.0;
  log.for_each_record([&](const DataflashRecord& r) {
    ++records;
    for (std::size_t c = 0; c < r.format().format.size(); ++c) {
      if (r.column_is_numeric(c)) sink += r.number(c) == 0.0 ? 0.0 : 1.0;
      sink += static_cast<double>(r.text(c).size());
    }
  });
  if (records > log.record_count()) return "for_each_record saw more records than the scan";
  if (!std::isfinite(sink)) return "unreachable";
  return check_log(parse_dataflash_attitude_log(text, source).attitude);
}

std::string check_ulog(const std::string& text, const std::string& source) {
  const UlogLog log(text, source);
  std::size_t messages = 0;
  double sink = 0.0;
  log.for_each_data([&](const UlogData& d) {
    ++messages;
    for (const UlogField& f : log.formats()[d.subscription().format].fields) {
      for (std::size_t i = 0; i < f.count && d.has(f, i); ++i) {
        sink += d.number(f, i) == 0.0 ? 0.0 : 1.0;
      }
    }
  });
  if (messages != log.data_message_count()) return "for_each_data saw another number of messages";
  if (!std::isfinite(sink)) return "unreachable";
  return check_log(parse_ulog_attitude_log(text, source).attitude);
}

std::string load(Target target, const std::string& text) {
  const std::string source = source_name(target);
  switch (target) {
    case Target::kVehicleYaml:
      return check_vehicle(parse_vehicle_yaml(text, source));
    case Target::kScenarioYaml:
      return check_scenario(parse_scenario_yaml(text, source, MAVMPC_FUZZ_SCENARIO_DIR));
    case Target::kTrajectoryCsv: {
      const CsvTrajectory traj = CsvTrajectory::from_text(text, source);
      return check_trajectory(traj, traj.start_time_s(), traj.duration_s());
    }
    case Target::kSysidLog:
      return check_log(parse_attitude_log_csv(text, source));
    case Target::kMavlinkStream:
      return check_mavlink_stream(text);
    case Target::kDataflashLog:
      return check_dataflash(text, source);
    case Target::kUlogLog:
      return check_ulog(text, source);
  }
  return "unknown target";
}

}  // namespace

const std::vector<Target>& all_targets() {
  static const std::vector<Target> targets = {
      Target::kVehicleYaml,   Target::kScenarioYaml, Target::kTrajectoryCsv, Target::kSysidLog,
      Target::kMavlinkStream, Target::kDataflashLog, Target::kUlogLog};
  return targets;
}

const char* target_name(Target target) {
  switch (target) {
    case Target::kVehicleYaml:
      return "vehicle_yaml";
    case Target::kScenarioYaml:
      return "scenario_yaml";
    case Target::kTrajectoryCsv:
      return "trajectory_csv";
    case Target::kSysidLog:
      return "sysid_log";
    case Target::kMavlinkStream:
      return "mavlink_stream";
    case Target::kDataflashLog:
      return "dataflash_log";
    case Target::kUlogLog:
      return "ulog_log";
  }
  return "unknown";
}

std::optional<Target> target_from_name(const std::string& name) {
  for (Target t : all_targets()) {
    if (name == target_name(t)) return t;
  }
  return std::nullopt;
}

const char* source_name(Target target) {
  if (target == Target::kMavlinkStream) return "fuzz_input.mavlink";
  if (target == Target::kDataflashLog) return "fuzz_input.BIN";
  if (target == Target::kUlogLog) return "fuzz_input.ulg";
  return (target == Target::kVehicleYaml || target == Target::kScenarioYaml) ? "fuzz_input.yaml"
                                                                             : "fuzz_input.csv";
}

Outcome run_one(Target target, const std::string& text) {
  Outcome out;
  try {
    out.problem = load(target, text);
    out.loaded = out.problem.empty();
  } catch (const ConfigError& e) {
    out.error = e.what();
    if (out.error.empty()) {
      out.problem = "ConfigError with an empty message";
    } else if (out.error.find(source_name(target)) == std::string::npos) {
      out.problem = "ConfigError not naming the source '" + std::string(source_name(target)) +
                    "': " + out.error;
    }
  } catch (const std::exception& e) {
    out.problem =
        std::string("exception other than ConfigError (") + typeid(e).name() + "): " + e.what();
  } catch (...) {
    out.problem = "exception of unknown type (not ConfigError)";
  }
  return out;
}

}  // namespace mavmpc::fuzz
