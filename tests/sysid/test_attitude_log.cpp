// CSV loader of attitude logs: good files and every kind of bad one.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/core/types.hpp"
#include "mavmpc/sysid/attitude_log.hpp"

namespace mavmpc {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

/// A comment line, the header, then n rows of five numbers (plus `extra` cells per row).
std::string good_csv(int n, const std::string& header = "t,roll_cmd,roll,pitch_cmd,pitch",
                     const std::string& extra = "") {
  std::string s = "# a comment line\n" + header + "\n";
  for (int i = 0; i < n; ++i) {
    s += std::to_string(0.01 * i) + "," + std::to_string(0.1 * (i % 7)) + ",0.01," +
         std::to_string(-0.05 * (i % 3)) + ",0.02" + extra + "\n";
  }
  return s;
}

std::string error_of(const std::string& text, const AttitudeLogColumns& c = {}) {
  try {
    parse_attitude_log_csv(text, "flight.csv", c);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<no error>";
}

/// Replaces line `line` (1-based) of text.
std::string with_line(const std::string& text, int line, const std::string& content) {
  std::string out;
  int n = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    ++n;
    out += (n == line ? content : text.substr(pos, end - pos)) + "\n";
    pos = end + 1;
  }
  return out;
}

TEST(AttitudeLog, ParsesDefaultColumnsAndExtraColumns) {
  const AttitudeLog log = parse_attitude_log_csv(
      good_csv(30, " t , roll_cmd, roll,pitch_cmd ,pitch, battery", ",12.1"), "x.csv");
  ASSERT_EQ(log.size(), 30u);
  EXPECT_EQ(log.source, "x.csv");
  EXPECT_DOUBLE_EQ(log.time_s[3], 0.03);
  EXPECT_DOUBLE_EQ(log.roll_cmd_rad[3], 0.3);
  EXPECT_DOUBLE_EQ(log.pitch_cmd_rad[4], -0.05);
  EXPECT_DOUBLE_EQ(log.pitch_rad[5], 0.02);
  EXPECT_TRUE(log.yaw_rate_cmd_radps.empty());
  EXPECT_TRUE(log.thrust_n.empty());
}

TEST(AttitudeLog, CustomColumnNamesDegreesAndOptionalColumns) {
  std::string s = "time,rc_deg,r_deg,pc_deg,p_deg,yr_deg_s,thr\n";
  for (int i = 0; i < 25; ++i) s += std::to_string(i) + ",10,5,-20,1,90,33.5\n";
  AttitudeLogColumns c;
  c.time = "time";
  c.roll_cmd = "rc_deg";
  c.roll = "r_deg";
  c.pitch_cmd = "pc_deg";
  c.pitch = "p_deg";
  c.yaw_rate_cmd = "yr_deg_s";
  c.thrust = "thr";
  const AttitudeLog log = parse_attitude_log_csv(s, "deg.csv", c);
  ASSERT_EQ(log.size(), 25u);
  EXPECT_NEAR(log.roll_cmd_rad[0], 10.0 * kPi / 180.0, 1e-15);
  EXPECT_NEAR(log.pitch_cmd_rad[0], -20.0 * kPi / 180.0, 1e-15);
  ASSERT_EQ(log.yaw_rate_cmd_radps.size(), 25u);
  EXPECT_NEAR(log.yaw_rate_cmd_radps[0], kPi / 2.0, 1e-15);
  ASSERT_EQ(log.thrust_n.size(), 25u);
  EXPECT_DOUBLE_EQ(log.thrust_n[7], 33.5);
}

TEST(AttitudeLog, MissingColumnNamesFileLineAndColumn) {
  const std::string e = error_of(good_csv(30, "t,roll_cmd,roll,pitch_command,pitch"));
  EXPECT_THAT(e, AllOf(HasSubstr("flight.csv:2:"), HasSubstr("missing column 'pitch_cmd'"),
                       HasSubstr("pitch_command")));
}

TEST(AttitudeLog, DuplicatedColumnIsAnError) {
  EXPECT_THAT(error_of(good_csv(30, "t,roll_cmd,roll,pitch_cmd,roll")),
              AllOf(HasSubstr("flight.csv:2:"), HasSubstr("'roll' appears twice")));
}

TEST(AttitudeLog, NonNumericCellNamesLineColumnAndCell) {
  // Line 1 comment, 2 header, data from line 3: line 10 is the 8th row.
  const std::string text = with_line(good_csv(30), 10, "0.07,0.1,abc,0,0");
  EXPECT_THAT(error_of(text), AllOf(HasSubstr("flight.csv:10:"), HasSubstr("column 'roll'"),
                                    HasSubstr("'abc' is not a number")));
  EXPECT_THAT(error_of(with_line(good_csv(30), 11, "0.08,0.1,0.2,,0")),
              AllOf(HasSubstr("flight.csv:11:"), HasSubstr("column 'pitch_cmd'")));
}

TEST(AttitudeLog, NanAndInfinityAreErrors) {
  EXPECT_THAT(error_of(with_line(good_csv(30), 7, "0.04,nan,0,0,0")),
              AllOf(HasSubstr("flight.csv:7:"), HasSubstr("column 'roll_cmd' is NaN")));
  EXPECT_THAT(error_of(with_line(good_csv(30), 8, "0.05,0,0,0,-inf")),
              AllOf(HasSubstr("flight.csv:8:"), HasSubstr("column 'pitch' is infinite")));
}

TEST(AttitudeLog, NonMonotonicTimeNamesTheLine) {
  // Row 5 (line 7) repeats the time of row 4.
  EXPECT_THAT(error_of(with_line(good_csv(30), 8, "0.04,0,0,0,0")),
              AllOf(HasSubstr("flight.csv:8:"), HasSubstr("not after the previous 0.04"),
                    HasSubstr("time must increase")));
}

TEST(AttitudeLog, WrongCellCountNamesTheLine) {
  EXPECT_THAT(error_of(with_line(good_csv(30), 5, "0.02,0,0,0")),
              AllOf(HasSubstr("flight.csv:5:"), HasSubstr("row has 4 cells, the header has 5")));
}

TEST(AttitudeLog, TooShortLogIsAnError) {
  EXPECT_THAT(error_of(good_csv(static_cast<int>(kMinAttitudeLogSamples) - 1)),
              AllOf(HasSubstr("flight.csv:"), HasSubstr("log too short: 19 data rows"),
                    HasSubstr("at least 20")));
  EXPECT_THAT(error_of("# only a comment\n"), HasSubstr("flight.csv: no header row"));
  EXPECT_NO_THROW(parse_attitude_log_csv(good_csv(20), "ok.csv"));
}

TEST(AttitudeLog, FileErrorsNameTheFile) {
  const std::string dir = std::string(MAVMPC_SOURCE_DIR) + "/tests/data/sysid/";
  try {
    load_attitude_log_csv(dir + "bad_time.csv");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("bad_time.csv:33:"), HasSubstr("not after")));
  }
  EXPECT_THROW(
      {
        try {
          load_attitude_log_csv(dir + "does_not_exist.csv");
        } catch (const ConfigError& e) {
          EXPECT_THAT(e.what(), HasSubstr("does_not_exist.csv: cannot open"));
          throw;
        }
      },
      ConfigError);
}

TEST(AttitudeLog, ValidateRejectsInconsistentInMemoryLogs) {
  AttitudeLog log = parse_attitude_log_csv(good_csv(30), "mem");
  log.validate();
  log.roll_rad.pop_back();
  EXPECT_THROW(log.validate(), ConfigError);
  log = parse_attitude_log_csv(good_csv(30), "mem");
  log.pitch_rad[3] = std::nan("");
  EXPECT_THROW(log.validate(), ConfigError);
  log = parse_attitude_log_csv(good_csv(30), "mem");
  log.thrust_n = {1.0, 2.0};  // optional series must be empty or full length
  EXPECT_THROW(log.validate(), ConfigError);
}

}  // namespace
}  // namespace mavmpc
