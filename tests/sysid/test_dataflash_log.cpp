// ArduPilot DataFlash logs: the reader (formats, units, multipliers, framing errors, every
// truncation) and the attitude loop it yields (signals, segment, frames, units, the identified
// model and the throttle map), on synthetic logs written here record by record.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/core/types.hpp"
#include "mavmpc/sysid/attitude_sysid.hpp"
#include "mavmpc/sysid/autopilot_log.hpp"
#include "mavmpc/sysid/dataflash_log.hpp"
#include "support/allocation_counter.hpp"
#include "sysid/dataflash_writer.hpp"

namespace mavmpc {
namespace {

using test::DataflashWriter;
using ::testing::HasSubstr;

constexpr double kDeg = kPi / 180.0;
constexpr double kFineStep_s = 0.0025;  // ANG at 400 Hz
constexpr double kStart_s = 1.0;
constexpr double kGuidedFrom_s = 6.0;
constexpr double kGuidedTo_s = 24.0;
constexpr double kEnd_s = 26.0;

enum Type { kUnit = 64, kFmtu, kMult, kParm, kMode, kAtt, kAng, kGuia, kCtun };

/// What the synthetic flight logs and how.
struct Flight {
  bool ang = true;               ///< log the fast attitude
  bool guia = true;              ///< log the guided attitude target
  bool fmtu = true;              ///< log FMTU records
  std::string angle_char = "f";  ///< format character of ATT's angles ('c': centidegrees)
  char angle_unit = 'd';         ///< UNIT id of the angles ('d' deg, 'r' rad, 'm' metres)
  double k = 0.95, tau_s = 0.15, delay_s = 0.03;
  double yaw_deg = 30.0;
  double guided_amplitude_deg = 5.0;
  double stabilize_amplitude_deg = 1.0;
  int guided_steps = 0;  ///< 0: the whole timeline; otherwise only that many fine steps
  /// Each GUIA record is preceded by one at the same TimeUS with a stale value, as ArduCopter
  /// writes when two set-points arrive in one loop: the later one is the command.
  bool duplicate_guia = false;
};

/// The logged (FRD, as ArduPilot writes them) roll and pitch command and response on the
/// fine grid, for checks.
struct Truth {
  std::vector<double> t_s, roll_cmd_deg, pitch_cmd_deg, roll_deg, pitch_deg;
  std::size_t records = 0;
};

double doublet(double t, double period_s) { return std::fmod(t, period_s) < period_s / 2 ? 1 : -1; }

std::string write_flight(const Flight& f, Truth* truth = nullptr) {
  DataflashWriter w;
  std::size_t records = 1;
  const auto rec = [&](int type, const std::vector<DataflashWriter::Value>& v) {
    w.record(type, v);
    ++records;
  };
  const auto fmt = [&](int type, const char* name, const std::string& chars, const char* cols) {
    w.format(type, name, chars, cols);
    ++records;
  };
  const std::string a = f.angle_char;
  fmt(kUnit, "UNIT", "QbZ", "TimeUS,Id,Label");
  fmt(kFmtu, "FMTU", "QBNN", "TimeUS,FmtType,UnitIds,MultIds");
  fmt(kMult, "MULT", "Qbd", "TimeUS,Id,Mult");
  fmt(kParm, "PARM", "QNff", "TimeUS,Name,Value,Default");
  fmt(kMode, "MODE", "QMBB", "TimeUS,Mode,ModeNum,Rsn");
  fmt(kAtt, "ATT", "Q" + a + a + a + a + a + a + "B",
      "TimeUS,DesRoll,Roll,DesPitch,Pitch,DesYaw,Yaw,AEKF");
  fmt(kAng, "ANG", "Qfffffff", "TimeUS,DesRoll,Roll,DesPitch,Pitch,DesYaw,Yaw,Dt");
  fmt(kGuia, "GUIA", "QBffffffff",
      "TimeUS,Type,Roll,Pitch,Yaw,RollRt,PitchRt,YawRt,Thrust,ClimbRt");
  fmt(kCtun, "CTUN", "Qfff", "TimeUS,ThI,ThO,ThH");
  for (const auto& [id, label] : std::vector<std::pair<char, const char*>>{
           {'-', ""}, {'s', "s"}, {'d', "deg"}, {'r', "rad"}, {'m', "m"}, {'k', "deg/s"}}) {
    rec(kUnit, {0.0, double(id), std::string(label)});
  }
  for (const auto& [id, m] : std::vector<std::pair<char, double>>{
           {'-', 0.0}, {'0', 1.0}, {'F', 1e-6}, {'B', 0.01}, {'?', 1.0}}) {
    rec(kMult, {0.0, double(id), m});
  }
  if (f.fmtu) {
    const std::string u(1, f.angle_unit);
    // A centidegree column ('c') carries its own x0.01; FMTU restates it as multiplier 'B'.
    const std::string m = f.angle_char == "c" ? "B" : "0";
    rec(kFmtu, {0.0, double(kParm), std::string("s---"), std::string("F---")});
    rec(kFmtu, {0.0, double(kMode), std::string("s---"), std::string("F---")});
    rec(kFmtu,
        {0.0, double(kAtt), "s" + u + u + u + u + u + u + "-", "F" + m + m + m + m + m + m + "-"});
    rec(kFmtu,
        {0.0, double(kAng), "s" + u + u + u + u + u + u + "s", "F000000" + std::string("0")});
    rec(kFmtu, {0.0, double(kGuia), "s-" + u + u + u + "kkk--", std::string("F-000000--")});
    rec(kFmtu, {0.0, double(kCtun), std::string("s---"), std::string("F---")});
  }
  rec(kParm, {0.0, std::string("MOT_THST_HOVER"), 0.35, 0.35});
  rec(kParm, {0.0, std::string("MOT_THST_EXPO"), 0.65, 0.65});

  const int n = f.guided_steps > 0
                    ? f.guided_steps
                    : static_cast<int>(std::lround((kEnd_s - kStart_s) / kFineStep_s));
  std::vector<double> roll_cmd(n), pitch_cmd(n), t(n);
  double guia_roll = 0.0, guia_pitch = 0.0;
  for (int i = 0; i < n; ++i) {
    t[i] = kStart_s + i * kFineStep_s;
    const bool guided = t[i] >= kGuidedFrom_s && t[i] < kGuidedTo_s;
    if (guided && i % 8 == 0) {  // GUIA at 50 Hz: the command changes only then
      guia_roll = f.guided_amplitude_deg * doublet(t[i] - kGuidedFrom_s, 2.0);
      guia_pitch = 0.8 * f.guided_amplitude_deg * doublet(t[i] - kGuidedFrom_s + 0.3, 3.0);
    }
    roll_cmd[i] = guided                 ? guia_roll
                  : t[i] < kGuidedFrom_s ? f.stabilize_amplitude_deg * doublet(t[i], 1.0)
                                         : 0.0;
    pitch_cmd[i] = guided ? guia_pitch : 0.0;
  }
  const std::vector<double> roll =
      simulate_first_order(roll_cmd, kFineStep_s, f.k, f.tau_s, f.delay_s, 0.0);
  const std::vector<double> pitch =
      simulate_first_order(pitch_cmd, kFineStep_s, f.k, f.tau_s, f.delay_s, 0.0);

  rec(kMode, {kStart_s * 1e6 - 500, 0.0, 0.0, 1.0});
  for (int i = 0; i < n; ++i) {
    const double us = std::round(t[i] * 1e6);
    if (i > 0 && t[i - 1] < kGuidedFrom_s && t[i] >= kGuidedFrom_s) {
      rec(kMode, {us - 100, 20.0, 20.0, 2.0});
    }
    if (i > 0 && t[i - 1] < kGuidedTo_s && t[i] >= kGuidedTo_s) {
      rec(kMode, {us - 100, 0.0, 0.0, 2.0});
    }
    const bool guided = t[i] >= kGuidedFrom_s && t[i] < kGuidedTo_s;
    if (f.guia && guided && i % 8 == 0) {
      if (f.duplicate_guia) {
        rec(kGuia, {us, 1.0, -roll_cmd[i], 0.0, f.yaw_deg, 0.0, 0.0, 0.0, 0.4, 0.0});
      }
      rec(kGuia, {us, 1.0, roll_cmd[i], pitch_cmd[i], f.yaw_deg, 0.0, 0.0, 0.0, 0.4, 0.0});
    }
    if (f.ang) {
      rec(kAng, {us, roll_cmd[i], roll[i], pitch_cmd[i], pitch[i], f.yaw_deg, f.yaw_deg, 0.0025});
    }
    if (i % 40 == 0) {  // ATT and CTUN at 10 Hz
      rec(kAtt, {us, roll_cmd[i], roll[i], pitch_cmd[i], pitch[i], f.yaw_deg, f.yaw_deg, 0.0});
      rec(kCtun, {us, 0.4, guided ? 0.41 : 0.3, 0.35});
    }
  }
  if (truth) {
    *truth = {t, roll_cmd, pitch_cmd, roll, pitch, records};
  }
  return w.bytes();
}

Flight steps(int n) {
  Flight f;
  f.guided_steps = n;
  return f;
}

Flight without_ang() {
  Flight f;
  f.ang = false;
  return f;
}

std::string error_of(const std::string& bytes, const FlightLogWindow& window = {}) {
  try {
    parse_dataflash_attitude_log(bytes, "flight.BIN", window);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(DataflashLog, ReadsFormatsUnitsAndEveryRecord) {
  Truth truth;
  const DataflashLog log(write_flight({}, &truth), "flight.BIN");
  EXPECT_EQ(log.record_count(), truth.records);
  const DataflashFormat* att = log.find_format("ATT");
  ASSERT_NE(att, nullptr);
  EXPECT_EQ(att->type, kAtt);
  EXPECT_EQ(att->length, 3u + 8 + 6 * 4 + 1);
  EXPECT_EQ(att->column("Pitch"), 4);
  EXPECT_EQ(att->offsets[4], 8u + 3 * 4);
  EXPECT_DOUBLE_EQ(log.si_scale(*att, 2, DataflashQuantity::kAngle), kDeg);
  EXPECT_DOUBLE_EQ(log.si_scale(*att, 0, DataflashQuantity::kTime), 1e-6);
  EXPECT_EQ(log.find_format("NONE"), nullptr);
  std::size_t seen = 0, ang = 0;
  std::string parm_names;
  log.for_each_record([&](const DataflashRecord& r) {
    ++seen;
    if (r.format().name == "PARM") parm_names += std::string(r.text(1)) + ";";
    if (r.format().name == "ANG" && ang++ == 1000) {
      EXPECT_NEAR(r.number(0) * 1e-6, truth.t_s[1000], 1e-9);
      EXPECT_NEAR(r.number(2), truth.roll_deg[1000], 1e-5);  // a float column
    }
  });
  EXPECT_EQ(seen, truth.records);
  EXPECT_EQ(ang, truth.t_s.size());
  EXPECT_EQ(parm_names, "MOT_THST_HOVER;MOT_THST_EXPO;");
}

TEST(DataflashAttitude, GuidedNoGpsSegmentFromGuiaAndAngInMavmpcFrames) {
  Truth truth;
  const AutopilotAttitudeLog log = parse_dataflash_attitude_log(write_flight({}, &truth), "f.BIN");
  EXPECT_EQ(log.format, FlightLogFormat::kDataflash);
  EXPECT_EQ(log.command_signal, "GUIA.Roll, GUIA.Pitch");
  EXPECT_EQ(log.response_signal, "ANG.Roll, ANG.Pitch");
  EXPECT_EQ(log.segment_reason, "mode 20 (GUIDED_NOGPS)");
  EXPECT_NEAR(log.segment_start_s, kGuidedFrom_s, 1e-9);  // the first GUIA record
  EXPECT_NEAR(log.segment_end_s, kGuidedTo_s - kFineStep_s, 1e-9);
  // Every ANG sample of the span, roll as logged and pitch negated (FRD -> FLU), in rad; the
  // command the last GUIA at or before each sample.
  const std::size_t first =
      static_cast<std::size_t>(std::lround((kGuidedFrom_s - kStart_s) / kFineStep_s));
  ASSERT_EQ(log.attitude.size(),
            static_cast<std::size_t>(std::lround((kGuidedTo_s - kGuidedFrom_s) / kFineStep_s)));
  for (std::size_t i = 0; i < log.attitude.size(); i += 97) {
    const std::size_t j = first + i;
    EXPECT_NEAR(log.attitude.time_s[i], truth.t_s[j], 1e-9);
    EXPECT_NEAR(log.attitude.roll_rad[i], truth.roll_deg[j] * kDeg, 1e-6) << i;
    EXPECT_NEAR(log.attitude.pitch_rad[i], -truth.pitch_deg[j] * kDeg, 1e-6) << i;
    EXPECT_NEAR(log.attitude.roll_cmd_rad[i], truth.roll_cmd_deg[j] * kDeg, 1e-6) << i;
    EXPECT_NEAR(log.attitude.pitch_cmd_rad[i], -truth.pitch_cmd_deg[j] * kDeg, 1e-6) << i;
  }
  EXPECT_TRUE(log.attitude.thrust_n.empty());
  EXPECT_EQ(log.throttle.hover_throttle.value_or(-1), 0.35f);
  EXPECT_EQ(log.throttle.thrust_curve_value.value_or(-1), 0.65f);
  EXPECT_EQ(log.throttle.thrust_model_factor.value_or(-1), 0.0);
  EXPECT_NEAR(log.throttle.median_throttle.value_or(-1), 0.41, 1e-6);
  EXPECT_EQ(log.throttle.throttle_signal, "CTUN.ThO");
  const std::string yaml = mavlink_throttle_yaml(log.throttle);
  EXPECT_THAT(yaml, HasSubstr("hover_throttle: 0.35 "));
  EXPECT_THAT(yaml, HasSubstr("thrust_model_factor: 0 "));
  EXPECT_THAT(yaml, HasSubstr("MOT_THST_EXPO 0.65"));
}

TEST(DataflashAttitude, IdentifiesTheLoggedLoop) {
  Flight f;
  f.k = 0.93;
  f.tau_s = 0.14;
  f.delay_s = 0.04;
  const AutopilotAttitudeLog log = parse_dataflash_attitude_log(write_flight(f), "f.BIN");
  SysidSettings s;
  s.fit_delay = true;
  const AttitudeIdentification id = identify_attitude_model(log.attitude, s);
  for (const AxisFit* a : {&id.roll, &id.pitch}) {
    EXPECT_NEAR(a->gain, 0.93, 2e-3) << a->axis;
    EXPECT_NEAR(a->time_constant_s, 0.14, 2e-3) << a->axis;
    EXPECT_NEAR(a->delay_s, 0.04, 2e-3) << a->axis;
    EXPECT_TRUE(a->warnings.empty()) << a->axis << ": " << a->warnings.front().message;
  }
}

TEST(DataflashAttitude, TheLaterOfTwoGuiaAtOneTimeIsTheCommand) {
  Flight f;
  f.duplicate_guia = true;
  Truth truth;
  const AutopilotAttitudeLog log = parse_dataflash_attitude_log(write_flight(f, &truth), "f.BIN");
  const std::size_t first =
      static_cast<std::size_t>(std::lround((kGuidedFrom_s - kStart_s) / kFineStep_s));
  for (std::size_t i = 0; i < log.attitude.size(); i += 101) {
    EXPECT_NEAR(log.attitude.roll_cmd_rad[i], truth.roll_cmd_deg[first + i] * kDeg, 1e-6) << i;
  }
}

TEST(DataflashAttitude, FallsBackToAttWithoutAngAndGuia) {
  Flight f;
  f.ang = false;
  AutopilotAttitudeLog log = parse_dataflash_attitude_log(write_flight(f), "f.BIN");
  EXPECT_EQ(log.response_signal, "ATT.Roll, ATT.Pitch");
  EXPECT_EQ(log.command_signal, "GUIA.Roll, GUIA.Pitch");
  EXPECT_EQ(log.attitude.size(), 180u);  // 18 s of ATT at 10 Hz
  f.guia = false;
  log = parse_dataflash_attitude_log(write_flight(f), "f.BIN");
  EXPECT_EQ(log.command_signal, "ATT.DesRoll, ATT.DesPitch");
  // Without GUIA the attitude command still varies most in GUIDED_NOGPS, the preferred mode.
  EXPECT_EQ(log.segment_reason, "mode 20 (GUIDED_NOGPS)");
}

TEST(DataflashAttitude, LongestVaryingSpanOfAnyModeWithoutGuidedNoGps) {
  Flight f;
  f.guided_amplitude_deg = 0.1;  // GUIDED_NOGPS without excitation: STABILIZE is chosen
  const AutopilotAttitudeLog log = parse_dataflash_attitude_log(write_flight(f), "f.BIN");
  EXPECT_EQ(log.segment_reason, "mode 0 (STABILIZE)");
  EXPECT_EQ(log.command_signal, "ATT.DesRoll, ATT.DesPitch");
  EXPECT_LT(log.segment_end_s, kGuidedFrom_s);
}

TEST(DataflashAttitude, FromToSelectsTheWindow) {
  FlightLogWindow w;
  w.from_s = 10.0;
  w.to_s = 12.0;
  const AutopilotAttitudeLog log = parse_dataflash_attitude_log(write_flight({}), "f.BIN", w);
  EXPECT_EQ(log.segment_reason, "--from/--to");
  EXPECT_NEAR(log.segment_start_s, 10.0, 1e-9);
  EXPECT_NEAR(log.segment_end_s, 12.0, 1e-9);
  EXPECT_EQ(log.attitude.size(), 801u);
  w.from_s = 100.0;
  w.to_s = 200.0;
  EXPECT_THAT(error_of(write_flight({}), w), HasSubstr("outside the log's attitude samples"));
}

TEST(DataflashAttitude, UnitsAsLogged) {
  Truth deg_truth;
  const AutopilotAttitudeLog in_deg =
      parse_dataflash_attitude_log(write_flight(without_ang(), &deg_truth), "f.BIN");
  // Centidegrees (int16 x 100, FMTU multiplier 'B' restating it): scaled once, not twice.
  Flight centi;
  centi.ang = false;
  centi.angle_char = "c";
  const AutopilotAttitudeLog in_centideg =
      parse_dataflash_attitude_log(write_flight(centi), "f.BIN");
  ASSERT_EQ(in_centideg.attitude.size(), in_deg.attitude.size());
  for (std::size_t i = 0; i < in_deg.attitude.size(); i += 17) {
    EXPECT_NEAR(in_centideg.attitude.roll_rad[i], in_deg.attitude.roll_rad[i], 0.006 * kDeg);
  }
  // Radians: the logged numbers are taken as radians.
  Flight rad;
  rad.ang = false;
  rad.angle_unit = 'r';
  rad.guided_amplitude_deg = 0.2;  // the numbers written: 0.2 rad here
  Truth rad_truth;
  const AutopilotAttitudeLog in_rad =
      parse_dataflash_attitude_log(write_flight(rad, &rad_truth), "f.BIN");
  ASSERT_GT(in_rad.attitude.size(), 100u);
  for (std::size_t i = 0; i < in_rad.attitude.size(); i += 13) {
    const auto j =
        static_cast<std::size_t>(std::lround((in_rad.attitude.time_s[i] - kStart_s) / kFineStep_s));
    EXPECT_NEAR(in_rad.attitude.roll_cmd_rad[i], rad_truth.roll_cmd_deg[j], 1e-6);
    EXPECT_NEAR(in_rad.attitude.roll_rad[i], rad_truth.roll_deg[j], 1e-6);
  }
  Flight metres;
  metres.angle_unit = 'm';
  metres.ang = false;
  EXPECT_THAT(error_of(write_flight(metres)),
              HasSubstr("flight.BIN: GUIA.Roll: logged in 'm', expected deg, degheading or rad"));
  Flight no_fmtu;
  no_fmtu.fmtu = false;
  EXPECT_THAT(error_of(write_flight(no_fmtu)),
              HasSubstr("no FMTU record for GUIA, so the column's unit is unknown"));
}

TEST(DataflashAttitude, NoVaryingSegmentIsAnErrorNamingTheSpans) {
  Flight f;
  f.guided_amplitude_deg = 0.1;
  f.stabilize_amplitude_deg = 0.1;
  const std::string e = error_of(write_flight(f));
  EXPECT_THAT(e, HasSubstr("flight.BIN: no flight segment where the attitude command varies"));
  EXPECT_THAT(e, HasSubstr("mode 20 (GUIDED_NOGPS) [6, 24] s: command std 0.1 deg"));
  EXPECT_THAT(e, HasSubstr("give --from/--to"));
}

TEST(DataflashLog, MalformedFilesNameTheByteAndRecord) {
  EXPECT_THAT(error_of(""), HasSubstr("flight.BIN: no whole DataFlash record (empty file)"));
  EXPECT_THAT(error_of("t,roll\n"), HasSubstr("flight.BIN: byte 0: expected a record header"));
  std::string good = write_flight(steps(100));
  // A record of an undeclared type.
  std::string bad = good + std::string("\xA3\x95\x07", 3);
  EXPECT_THAT(error_of(bad), HasSubstr("byte " + std::to_string(good.size()) +
                                       ": record of type 7, which no FMT record declares"));
  // Garbage between records.
  bad = good;
  bad.insert(89 * 3, "xy");
  EXPECT_THAT(error_of(bad), HasSubstr("byte 267: expected a record header 0xA3 0x95, found 0x78"));
  // An FMT whose format and length disagree.
  DataflashWriter w;
  w.format(70, "BAD", "Qf", "TimeUS,X");
  w.mutable_bytes()[89 + 4] = 20;  // Length byte of the second FMT record
  EXPECT_THAT(error_of(w.bytes()),
              HasSubstr("byte 89: record FMT: type 70 'BAD' format 'Qf': the columns add up to 15 "
                        "bytes, the record says 20"));
  // A type redefined.
  DataflashWriter r;
  r.format(70, "ONE", "Qf", "TimeUS,X");
  r.format(70, "TWO", "Qf", "TimeUS,X");
  EXPECT_THAT(error_of(r.bytes()), HasSubstr("redefines type 70 ('ONE'"));
  // Valid framing but no attitude message.
  EXPECT_THAT(error_of(r.bytes().substr(0, 178)), HasSubstr("no ATT or ANG message"));
}

TEST(DataflashLog, ACutOffLastRecordIsReadWithANote) {
  const std::string whole = write_flight(steps(400));
  const DataflashLog full(whole, "flight.BIN");
  EXPECT_EQ(full.truncation_note(), "");
  // The last record is CTUN? ANG: 39 bytes; cut 5 of them off.
  const std::string cut = whole.substr(0, whole.size() - 5);
  const DataflashLog log(cut, "flight.BIN");
  EXPECT_EQ(log.record_count(), full.record_count() - 1);
  EXPECT_EQ(log.truncation_note(), "flight.BIN: byte " + std::to_string(whole.size() - 39) +
                                       ": the file ends inside record ANG (34 of 39 bytes); the "
                                       "records before it are read");
  const AutopilotAttitudeLog a = parse_dataflash_attitude_log(cut, "flight.BIN");
  ASSERT_EQ(a.notes.size(), 1u);
  EXPECT_EQ(a.notes[0], log.truncation_note());
  // Anything else at the end is not a cut-off record.
  EXPECT_THAT(error_of(whole + std::string(3, '\0')),
              HasSubstr("byte " + std::to_string(whole.size()) +
                        ": expected a record header 0xA3 0x95, found 0x00 0x00"));
}

TEST(DataflashLog, EveryTruncationLoadsWithANoteOrIsACleanError) {
  const std::string whole = write_flight(steps(400));
  ASSERT_LT(whole.size(), 20000u);
  std::size_t loaded = 0, refused = 0;
  // Every cut through the definitions, then every 7th (each record length is cut somewhere).
  for (std::size_t n = 0; n < whole.size(); n += n < 3000 ? 1 : 7) {
    const std::string part = whole.substr(0, n);
    try {
      const AutopilotAttitudeLog log = parse_dataflash_attitude_log(part, "flight.BIN");
      ++loaded;
      // Unless the cut falls between records, the note names where the file ends.
      if (!log.notes.empty()) {
        ASSERT_THAT(log.notes[0], HasSubstr("flight.BIN: byte ")) << n;
        ASSERT_THAT(log.notes[0], HasSubstr("the file ends inside")) << n;
      }
    } catch (const ConfigError& e) {
      ++refused;
      ASSERT_THAT(e.what(), HasSubstr("flight.BIN")) << n;
    }
  }
  // The cuts in the definitions or before 20 attitude samples are refused, the later ones load.
  EXPECT_GT(loaded, 500u);
  EXPECT_GT(refused, 2000u);
}

TEST(DataflashLog, NoAllocationPerRecord) {
  const auto allocations_to_visit = [](int n) {
    const DataflashLog log(write_flight(steps(n)), "f.BIN");
    double sum = 0.0;
    const auto visit = [&](const DataflashRecord& r) {
      for (std::size_t c = 0; c < r.format().format.size(); ++c) {
        if (r.column_is_numeric(c)) sum += r.number(c);
      }
    };
    test::AllocationScope scope;
    log.for_each_record(visit);
    const long allocations = scope.count();
    EXPECT_TRUE(std::isfinite(sum));
    return allocations;
  };
  EXPECT_EQ(allocations_to_visit(400), 0);
  EXPECT_EQ(allocations_to_visit(4000), 0);
}

TEST(FlightLogFormat, ChosenByContent) {
  EXPECT_EQ(detect_flight_log_format(write_flight(steps(10))), FlightLogFormat::kDataflash);
  EXPECT_EQ(detect_flight_log_format(std::string("ULog\x01\x12\x35\x01", 8)),
            FlightLogFormat::kUlog);
  EXPECT_EQ(detect_flight_log_format("t,roll_cmd,roll\n"), FlightLogFormat::kCsv);
  EXPECT_EQ(detect_flight_log_format(""), FlightLogFormat::kCsv);
}

}  // namespace
}  // namespace mavmpc
