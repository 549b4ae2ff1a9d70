// ArduPilot DataFlash log -> the attitude loop of one segment (declared in
// sysid/autopilot_log.hpp).
#include <cmath>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/sysid/autopilot_log.hpp"
#include "mavmpc/sysid/dataflash_log.hpp"
#include "sysid/flight_segments.hpp"

namespace mavmpc {
namespace {

using detail::AngleSeries;

// ArduCopter's mode number of GUIDED_NOGPS (ArduCopter/mode.h), the mode of attitude set-points.
constexpr int kGuidedNoGps = 20;

/// A numeric column of a message with its factor to SI.
struct Column {
  std::size_t index = 0;
  double scale = 1.0;
};

Column column_of(const DataflashLog& log, const DataflashFormat& f, const char* name,
                 DataflashQuantity quantity) {
  const int i = f.column(name);
  if (i < 0) {
    throw ConfigError(log.source() + ": message " + f.name + " (FMT at byte " +
                      std::to_string(f.fmt_offset) + ") has no column " + name);
  }
  const auto c = static_cast<std::size_t>(i);
  if (!f.decodable || f.format[c] == 'n' || f.format[c] == 'N' || f.format[c] == 'Z' ||
      f.format[c] == 'a') {
    throw ConfigError(log.where(f, c) + ": not a number (format '" + f.format + "')");
  }
  // A log without FMTU records (older ArduPilot) says no unit; a dimensionless column needs none.
  const bool unitless = quantity == DataflashQuantity::kDimensionless && f.unit_ids.empty();
  return {c, unitless ? 1.0 : log.si_scale(f, c, quantity)};
}

/// The time, roll, pitch and yaw columns of an attitude message (yaw for the exact frame change).
struct AttitudeColumns {
  const DataflashFormat* format = nullptr;
  Column time, roll, pitch, yaw;
};

AttitudeColumns attitude_columns(const DataflashLog& log, const char* message, const char* roll,
                                 const char* pitch, const char* yaw) {
  AttitudeColumns c;
  c.format = log.find_format(message);
  if (c.format == nullptr) return c;
  c.time = column_of(log, *c.format, "TimeUS", DataflashQuantity::kTime);
  c.roll = column_of(log, *c.format, roll, DataflashQuantity::kAngle);
  c.pitch = column_of(log, *c.format, pitch, DataflashQuantity::kAngle);
  c.yaw = column_of(log, *c.format, yaw, DataflashQuantity::kAngle);
  return c;
}

double value(const DataflashRecord& r, const Column& c) { return r.number(c.index) * c.scale; }

void push_attitude(AngleSeries& s, const DataflashLog& log, const DataflashRecord& r,
                   const AttitudeColumns& c, bool command) {
  const double t = value(r, c.time);
  const double roll = value(r, c.roll), pitch = value(r, c.pitch), yaw = value(r, c.yaw);
  if (!std::isfinite(t) || !std::isfinite(roll) || !std::isfinite(pitch) || !std::isfinite(yaw)) {
    throw ConfigError(log.where(r) + ": a time or angle is not finite");
  }
  if (command) s.drop_last_if_at(t);
  detail::require_increasing_time(s.time_s, t, [&] { return log.where(r); });
  s.push_ned_frd_euler(t, roll, pitch, yaw);
}

std::string mode_label(int mode) {
  std::string s = "mode " + std::to_string(mode);
  if (mode == kGuidedNoGps) s += " (GUIDED_NOGPS)";
  if (mode == 0) s += " (STABILIZE)";
  if (mode == 4) s += " (GUIDED)";
  return s;
}

}  // namespace

AutopilotAttitudeLog parse_dataflash_attitude_log(std::string bytes, const std::string& source,
                                                  const FlightLogWindow& window) {
  const DataflashLog log(std::move(bytes), source);
  const AttitudeColumns guia = attitude_columns(log, "GUIA", "Roll", "Pitch", "Yaw");
  const AttitudeColumns att_des = attitude_columns(log, "ATT", "DesRoll", "DesPitch", "DesYaw");
  const AttitudeColumns att = attitude_columns(log, "ATT", "Roll", "Pitch", "Yaw");
  const AttitudeColumns ang = attitude_columns(log, "ANG", "Roll", "Pitch", "Yaw");
  if (att.format == nullptr && ang.format == nullptr) {
    throw ConfigError(source +
                      ": the log has no ATT or ANG message (enable ATTITUDE_MED or "
                      "ATTITUDE_FAST in LOG_BITMASK)");
  }
  const DataflashFormat* ctun = log.find_format("CTUN");
  const Column throttle_out =
      ctun ? column_of(log, *ctun, "ThO", DataflashQuantity::kDimensionless) : Column{};
  const Column ctun_time =
      ctun ? column_of(log, *ctun, "TimeUS", DataflashQuantity::kTime) : Column{};
  const DataflashFormat* mode = log.find_format("MODE");
  const Column mode_time =
      mode ? column_of(log, *mode, "TimeUS", DataflashQuantity::kTime) : Column{};
  const std::size_t mode_column =
      mode ? column_of(log, *mode, "Mode", DataflashQuantity::kDimensionless).index : 0;
  const DataflashFormat* parm = log.find_format("PARM");
  const int parm_name = parm ? parm->column("Name") : -1;
  // (A format whose columns outnumber its type characters is not decodable, and not checked
  // against them: the index must be in both.)
  if (parm && (parm_name < 0 || static_cast<std::size_t>(parm_name) >= parm->format.size() ||
               parm->format[static_cast<std::size_t>(parm_name)] != 'N')) {
    throw ConfigError(source + ": message PARM has no text column Name");
  }
  const std::size_t parm_value =
      parm ? column_of(log, *parm, "Value", DataflashQuantity::kDimensionless).index : 0;

  AngleSeries guia_cmd, att_cmd, att_resp, ang_resp;
  detail::ScalarSeries throttle;
  std::vector<std::pair<double, int>> modes;
  std::optional<double> hover, expo;
  log.for_each_record([&](const DataflashRecord& r) {
    const DataflashFormat* f = &r.format();
    if (f == guia.format) push_attitude(guia_cmd, log, r, guia, true);
    if (f == att.format) {
      push_attitude(att_cmd, log, r, att_des, true);
      push_attitude(att_resp, log, r, att, false);
    }
    if (f == ang.format) push_attitude(ang_resp, log, r, ang, false);
    if (f == ctun) {
      const double t = value(r, ctun_time), u = value(r, throttle_out);
      if (std::isfinite(t) && std::isfinite(u)) {
        throttle.time_s.push_back(t);
        throttle.value.push_back(u);
      }
    }
    if (f == mode) {
      modes.emplace_back(value(r, mode_time), detail::state_number(r.number(mode_column)));
    }
    if (f == parm) {
      const std::string_view name = r.text(static_cast<std::size_t>(parm_name));
      const double v = r.number(parm_value);
      if (name == "MOT_THST_HOVER") hover = v;
      if (name == "MOT_THST_EXPO") expo = v;
    }
  });

  const AngleSeries& response_all = ang_resp.size() > 0 ? ang_resp : att_resp;
  std::vector<detail::FlightSpan> spans;
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const double end = i + 1 < modes.size() ? modes[i + 1].first : HUGE_VAL;
    spans.push_back(
        {modes[i].first, end, modes[i].second == kGuidedNoGps, mode_label(modes[i].second)});
  }
  if (spans.empty())
    spans.push_back({-HUGE_VAL, HUGE_VAL, false, "the whole log (no MODE record)"});
  // The guided attitude target where the span has it (GUIDED_NOGPS), else the attitude
  // controller's own target.
  const auto command_for = [&](double a, double b) -> const AngleSeries& {
    return detail::samples_in(guia_cmd.time_s, a, b) >= 2 ? guia_cmd : att_cmd;
  };
  const detail::ChosenSegment seg =
      detail::choose_segment(spans, command_for, response_all, window, source);

  AutopilotAttitudeLog out;
  out.format = FlightLogFormat::kDataflash;
  const AngleSeries& command = command_for(seg.start_s, seg.end_s);
  const bool fast =
      detail::samples_in(ang_resp.time_s, seg.start_s, seg.end_s) >= kMinAttitudeLogSamples;
  const AngleSeries& response = fast ? ang_resp : att_resp;
  out.command_signal =
      &command == &guia_cmd ? "GUIA.Roll, GUIA.Pitch" : "ATT.DesRoll, ATT.DesPitch";
  out.response_signal = fast ? "ANG.Roll, ANG.Pitch" : "ATT.Roll, ATT.Pitch";
  out.attitude = detail::sample_segment(command, response, seg.start_s, seg.end_s, source,
                                        out.response_signal);
  out.segment_start_s = out.attitude.time_s.front();
  out.segment_end_s = out.attitude.time_s.back();
  out.segment_reason = seg.reason;
  out.throttle.hover_throttle = hover;
  out.throttle.hover_throttle_parameter = "MOT_THST_HOVER";
  out.throttle.thrust_curve_value = expo;
  out.throttle.thrust_curve_parameter = "MOT_THST_EXPO";
  if (expo && *expo > 0.0) out.throttle.thrust_model_factor = 0.0;
  out.throttle.median_throttle = detail::median_in(throttle, seg.start_s, seg.end_s);
  if (ctun) out.throttle.throttle_signal = "CTUN.ThO";
  if (!log.truncation_note().empty()) out.notes.push_back(log.truncation_note());
  return out;
}

}  // namespace mavmpc
