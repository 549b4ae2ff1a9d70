// PX4 ULog: the reader and the attitude loop it yields, on two of pyulog's sample logs
// (tests/data/sysid/ulog/, see the README there) checked against the independent Python reader
// tests/sysid/ulog_reference.py, and on malformed and truncated files written here.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/sysid/attitude_sysid.hpp"
#include "mavmpc/sysid/autopilot_log.hpp"
#include "mavmpc/sysid/ulog_log.hpp"
#include "support/allocation_counter.hpp"
#include "support/file_text.hpp"

namespace mavmpc {
namespace {

using ::testing::HasSubstr;

const std::string kData = std::string(MAVMPC_SOURCE_DIR) + "/tests/data/sysid/ulog/";
const std::string kSmall = kData + "sample_log_small.ulg";
const std::string kAppended = kData + "sample_appended_multiple.ulg";

/// The independent reader's view of a file (and of the window [from, to] if given).
nlohmann::json reference(const std::string& path, const std::string& window = "") {
  const std::string cmd = "python3 " + std::string(MAVMPC_SOURCE_DIR) +
                          "/tests/sysid/ulog_reference.py " + path + " " + window;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return {};
  std::string out;
  char buf[4096];
  while (std::fgets(buf, sizeof(buf), p)) out += buf;
  EXPECT_EQ(pclose(p), 0) << cmd;
  return nlohmann::json::parse(out);
}

std::string window_args(double a, double b) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.9f %.9f", a, b);
  return buf;
}

/// The attitude log against the reference's samples: count, first, last and the sums.
void expect_same_samples(const AttitudeLog& log, const nlohmann::json& ref) {
  ASSERT_EQ(log.size(), ref["samples"].get<std::size_t>());
  const std::vector<const std::vector<double>*> series = {
      &log.time_s, &log.roll_cmd_rad, &log.roll_rad, &log.pitch_cmd_rad, &log.pitch_rad};
  for (std::size_t k = 0; k < series.size(); ++k) {
    double sum = 0.0;
    for (double v : *series[k]) sum += v;
    EXPECT_NEAR(sum, ref["sums"][k].get<double>(), 1e-9 * static_cast<double>(log.size()) + 1e-9)
        << "series " << k;
    EXPECT_NEAR(series[k]->front(), ref["first"][k].get<double>(), 1e-9) << "series " << k;
    EXPECT_NEAR(series[k]->back(), ref["last"][k].get<double>(), 1e-9) << "series " << k;
  }
}

TEST(UlogLog, SampleLogMatchesTheIndependentReader) {
  const nlohmann::json ref = reference(kSmall);
  const UlogLog log(test::file_text(kSmall), "sample_log_small.ulg");
  EXPECT_EQ(log.version(), 1);
  EXPECT_EQ(log.data_message_count(), ref["data_messages"].get<std::size_t>());
  EXPECT_EQ(log.formats().size(), ref["formats"].get<std::size_t>());
  EXPECT_DOUBLE_EQ(log.parameter("MPC_THR_HOVER").value_or(-1), ref["MPC_THR_HOVER"].get<double>());
  EXPECT_DOUBLE_EQ(log.parameter("THR_MDL_FAC").value_or(-1), ref["THR_MDL_FAC"].get<double>());
  EXPECT_FALSE(log.parameter("NO_SUCH_PARAM").has_value());
  const UlogSubscription* att = log.find_subscription("vehicle_attitude");
  ASSERT_NE(att, nullptr);
  std::size_t n = 0;
  log.for_each_data([&](const UlogData& d) { n += &d.subscription() == att ? 1 : 0; });
  EXPECT_EQ(n, ref["vehicle_attitude"].get<std::size_t>());
  const UlogFormat* f = log.find_format("vehicle_attitude");
  ASSERT_NE(f, nullptr);
  ASSERT_NE(f->field("q"), nullptr);
  EXPECT_EQ(f->field("q")->offset, 8u);
  EXPECT_EQ(f->field("q")->count, 4u);
}

TEST(UlogAttitude, SampleFlightSegmentIsTheArmedSpan) {
  const AutopilotAttitudeLog log = parse_ulog_attitude_log(test::file_text(kSmall), "small.ulg");
  const nlohmann::json all = reference(kSmall);
  ASSERT_EQ(all["armed_spans"].size(), 1u);
  const double armed_from = all["armed_spans"][0][0].get<double>();
  const double armed_to = all["armed_spans"][0][1].get<double>();
  EXPECT_EQ(log.segment_reason, "armed, nav_state 0");
  EXPECT_GE(log.segment_start_s, armed_from);
  EXPECT_LE(log.segment_end_s, armed_to);
  expect_same_samples(log.attitude, reference(kSmall, window_args(armed_from, armed_to)));
  EXPECT_EQ(log.command_signal, "vehicle_attitude_setpoint.q_d");
  EXPECT_EQ(log.response_signal, "vehicle_attitude.q");
  EXPECT_FLOAT_EQ(log.throttle.hover_throttle.value_or(-1), 0.45f);
  EXPECT_EQ(log.throttle.hover_throttle_parameter, "MPC_THR_HOVER");
  // THR_MDL_FAC = 0: PX4 does not linearise, so the log cannot give the thrust model factor.
  EXPECT_FALSE(log.throttle.thrust_model_factor.has_value());
  EXPECT_EQ(log.throttle.throttle_signal, "vehicle_attitude_setpoint.thrust_body[2]");
  EXPECT_THAT(mavlink_throttle_yaml(log.throttle),
              HasSubstr("THR_MDL_FAC is 0: the autopilot does not linearise"));
  // The identification runs on it (a short log: it warns, which is the point of warnings).
  const AttitudeIdentification id = identify_attitude_model(log.attitude);
  EXPECT_TRUE(id.has_warnings());
}

TEST(UlogAttitude, WindowMatchesTheIndependentReader) {
  FlightLogWindow w;
  w.from_s = 21.0;
  w.to_s = 24.5;
  const AutopilotAttitudeLog log = parse_ulog_attitude_log(test::file_text(kSmall), "small.ulg", w);
  EXPECT_EQ(log.segment_reason, "--from/--to");
  expect_same_samples(log.attitude, reference(kSmall, "21 24.5"));
}

TEST(UlogAttitude, AppendedDataAndTheOlderScalarThrust) {
  const std::string bytes = test::file_text(kAppended);
  const nlohmann::json ref = reference(kAppended);
  ASSERT_EQ(ref["appended_offsets"].size(), 3u);
  const UlogLog log(bytes, "appended.ulg");
  EXPECT_EQ(log.data_message_count(), ref["data_messages"].get<std::size_t>());
  // Never armed and a constant set-point: no segment to choose, the error says why.
  try {
    parse_ulog_attitude_log(bytes, "appended.ulg");
    ADD_FAILURE() << "expected an error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("appended.ulg: no flight segment where the attitude command"));
  }
  FlightLogWindow w;
  w.from_s = 0.0;
  w.to_s = 1e6;
  const AutopilotAttitudeLog a = parse_ulog_attitude_log(bytes, "appended.ulg", w);
  expect_same_samples(a.attitude, ref);
  EXPECT_EQ(a.throttle.throttle_signal, "vehicle_attitude_setpoint.thrust");
  EXPECT_FLOAT_EQ(a.throttle.hover_throttle.value_or(-1), 0.5f);
}

std::string small_log();

TEST(UlogLog, NoAllocationPerDataMessage) {
  const auto allocations_to_visit = [](const std::string& bytes) {
    const UlogLog log(bytes, "f.ulg");
    const UlogFormat* f = log.find_format("vehicle_attitude");
    double sum = 0.0;
    const auto visit = [&](const UlogData& d) {
      if (&log.formats()[d.subscription().format] == f) sum += d.number(*f->field("q"), 0);
    };
    test::AllocationScope scope;
    log.for_each_data(visit);
    const long allocations = scope.count();
    EXPECT_TRUE(std::isfinite(sum));
    return std::make_pair(allocations, log.data_message_count());
  };
  const auto few = allocations_to_visit(small_log());
  const auto many = allocations_to_visit(test::file_text(kSmall));
  EXPECT_GT(many.second, 100 * few.second);
  // The walk's msg_id table and the callback's wrapper, whatever the number of messages.
  EXPECT_EQ(many.first, few.first);
  EXPECT_LE(many.first, 2);
}

// --- Malformed and truncated files, written message by message. ---

std::string message(char type, const std::string& body) {
  std::string m;
  m += static_cast<char>(body.size() & 0xFF);
  m += static_cast<char>(body.size() >> 8);
  m += type;
  return m + body;
}

std::string u16(int v) {
  return std::string{static_cast<char>(v & 0xFF), static_cast<char>(v >> 8)};
}

std::string u64(std::uint64_t v) {
  std::string s;
  for (int i = 0; i < 8; ++i) s += static_cast<char>((v >> (8 * i)) & 0xFF);
  return s;
}

std::string f32(float v) {
  std::string s(4, '\0');
  std::memcpy(s.data(), &v, 4);
  return s;
}

const std::string kHeader = std::string("ULog\x01\x12\x35\x01", 8) + u64(0);

/// A small complete log: an attitude doublet, 40 samples of set-point and attitude.
std::string small_log() {
  std::string s = kHeader + message('B', std::string(40, '\0'));
  s += message('F', "vehicle_attitude:uint64_t timestamp;float[4] q;uint8_t[4] _padding0;");
  s += message('F', "vehicle_attitude_setpoint:uint64_t timestamp;float[4] q_d;");
  s += message('P', std::string(1, 19) + "float MPC_THR_HOVER" + f32(0.4f));
  s += message('A', std::string(1, '\0') + u16(0) + "vehicle_attitude");
  s += message('A', std::string(1, '\0') + u16(1) + "vehicle_attitude_setpoint");
  for (int i = 0; i < 40; ++i) {
    const double roll = (i / 10) % 2 ? 0.05 : -0.05;
    const std::string q =
        f32(float(std::cos(roll / 2))) + f32(float(std::sin(roll / 2))) + f32(0.f) + f32(0.f);
    s += message('D', u16(1) + u64(1000000 + 10000 * i) + q);
    s += message('D', u16(0) + u64(1005000 + 10000 * i) + q);  // trailing padding not logged
  }
  return s;
}

std::string error_of(const std::string& bytes) {
  try {
    parse_ulog_attitude_log(bytes, "f.ulg");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(UlogLog, SmallWrittenLogLoads) {
  const AutopilotAttitudeLog log = parse_ulog_attitude_log(small_log(), "f.ulg");
  EXPECT_EQ(log.attitude.size(), 40u);
  EXPECT_NEAR(log.attitude.roll_cmd_rad[0], -0.05, 1e-6);
  EXPECT_NEAR(log.attitude.roll_rad[15], 0.05, 1e-6);
  EXPECT_EQ(log.segment_reason, "the whole log (no vehicle_status)");
}

TEST(UlogLog, MalformedFilesNameTheByteAndMessage) {
  EXPECT_THAT(error_of("ULog"), HasSubstr("f.ulg: byte 0: 4 bytes, shorter than the 16-byte"));
  EXPECT_THAT(error_of(std::string(16, 'x')), HasSubstr("f.ulg: byte 0: not a ULog file"));
  std::string v2 = kHeader;
  v2[7] = 2;
  EXPECT_THAT(error_of(v2), HasSubstr("byte 7: ULog version 2"));
  std::string flags(40, '\0');
  flags[8] = 2;
  EXPECT_THAT(error_of(kHeader + message('B', flags)),
              HasSubstr("byte 16: message 'B': unknown incompatible flag set in byte 0 (2)"));
  EXPECT_THAT(error_of(kHeader + message('F', "a:uint8_t x;") + message('B', std::string(40, 0))),
              HasSubstr("byte 31: message 'B': flag bits must be the first message"));
  EXPECT_THAT(error_of(kHeader + message('F', "no colon")),
              HasSubstr("byte 16: format message: 'no colon' is not \"name:type field;...\""));
  EXPECT_THAT(error_of(kHeader + message('F', "a:b x;") + message('F', "b:a y;") +
                       message('A', std::string(1, 0) + u16(0) + "a")),
              HasSubstr("contains itself (recursive nested types)"));
  EXPECT_THAT(
      error_of(kHeader + message('F', "a:widget x;") + message('A', std::string(3, 0) + "a")),
      HasSubstr("field 'x' has type 'widget', which is neither a basic type nor a format"));
  EXPECT_THAT(error_of(kHeader + message('F', "a:float[0] x;")), HasSubstr("array of 0 elements"));
  EXPECT_THAT(error_of(kHeader + message('P', std::string(1, 12) + "double SOMEP" + f32(1))),
              HasSubstr("parameter 'double SOMEP' is not \"float NAME\" or \"int32_t NAME\""));
  const std::string defs = kHeader + message('F', "a:uint64_t timestamp;float x;");
  EXPECT_THAT(error_of(defs + message('A', std::string(1, 0) + u16(3) + "b")),
              HasSubstr("subscription to 'b', which no format defines"));
  const std::string sub = defs + message('A', std::string(1, 0) + u16(3) + "a");
  EXPECT_THAT(error_of(sub + message('A', std::string(1, 1) + u16(3) + "a")),
              HasSubstr("msg_id 3 is already 'a'"));
  EXPECT_THAT(error_of(sub + message('D', u16(4) + u64(0) + f32(0))),
              HasSubstr("data of msg_id 4, which no subscription declares"));
  EXPECT_THAT(error_of(sub + message('D', u16(3) + u64(0))),
              HasSubstr("data of 'a' has 8 bytes, its format has 12"));
  EXPECT_THAT(error_of(sub + message('F', "c:float y;")),
              HasSubstr("format definition in the data section"));
  EXPECT_THAT(error_of(kHeader + message('F', "x:uint8_t y;")),
              HasSubstr("f.ulg: the log has no topic vehicle_attitude_setpoint"));
  // A name given twice, found through one map of the formats (and of each format's fields).
  EXPECT_THAT(error_of(kHeader + message('F', "a:uint8_t x;") + message('F', "b:uint8_t x;") +
                       message('F', "a:float y;")),
              HasSubstr("byte 46: format message: format 'a' defined twice (first at byte 16)"));
  EXPECT_THAT(error_of(kHeader + message('F', "a:uint8_t x;float y;uint8_t x;")),
              HasSubstr("format 'a', field 'uint8_t x': duplicated field name"));
}

TEST(UlogLog, EveryTruncationIsACleanError) {
  const std::string whole = small_log();
  std::size_t cut_inside = 0;
  for (std::size_t n = 0; n < whole.size(); ++n) {
    const std::string e = error_of(whole.substr(0, n));
    if (e == "<no error>") continue;  // a cut between messages: a shorter, valid log
    ASSERT_THAT(e, HasSubstr("f.ulg")) << n;
    if (e.find("truncated") != std::string::npos || e.find("ends inside") != std::string::npos ||
        e.find("shorter than the 16-byte") != std::string::npos) {
      ++cut_inside;
    }
  }
  EXPECT_GT(cut_inside, whole.size() * 9 / 10);
  // And the real sample, cut every 401 bytes through its definitions and first data.
  const std::string sample = test::file_text(kSmall);
  for (std::size_t n = 0; n < 120000; n += 401) {
    ASSERT_THAT(error_of(sample.substr(0, n)), HasSubstr("f.ulg")) << n;
  }
}

}  // namespace
}  // namespace mavmpc
