#include "mavmpc/sysid/attitude_log.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/text_file.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/core/types.hpp"

namespace mavmpc {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// Factor from the file's unit to SI, chosen by the column-name convention of docs/design.md.
double unit_scale(const std::string& name) {
  return (ends_with(name, "_deg") || ends_with(name, "_deg_s")) ? kPi / 180.0 : 1.0;
}

void check_series(const AttitudeLog& log, const std::vector<double>& v, const char* name,
                  bool optional) {
  if (optional && v.empty()) return;
  if (v.size() != log.time_s.size()) {
    throw ConfigError(log.source + ": series '" + name + "' has " + std::to_string(v.size()) +
                      " samples, time has " + std::to_string(log.time_s.size()));
  }
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      throw ConfigError(log.source + ": sample " + std::to_string(i) + " of '" + name +
                        "' is not finite");
    }
  }
}

}  // namespace

void AttitudeLog::validate() const {
  if (time_s.size() < kMinAttitudeLogSamples) {
    throw ConfigError(source + ": log too short: " + std::to_string(time_s.size()) +
                      " samples, need at least " + std::to_string(kMinAttitudeLogSamples));
  }
  check_series(*this, time_s, "time", false);
  check_series(*this, roll_cmd_rad, "roll_cmd", false);
  check_series(*this, roll_rad, "roll", false);
  check_series(*this, pitch_cmd_rad, "pitch_cmd", false);
  check_series(*this, pitch_rad, "pitch", false);
  check_series(*this, yaw_rate_cmd_radps, "yaw_rate_cmd", true);
  check_series(*this, thrust_n, "thrust", true);
  for (std::size_t i = 1; i < time_s.size(); ++i) {
    if (!(time_s[i] > time_s[i - 1])) {
      throw ConfigError(source + ": time does not increase at sample " + std::to_string(i) + " (" +
                        format_number(time_s[i - 1]) + " then " + format_number(time_s[i]) + ")");
    }
  }
}

AttitudeLog parse_attitude_log_csv(const std::string& text, const std::string& source,
                                   const AttitudeLogColumns& columns) {
  AttitudeLog log;
  log.source = source;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  std::vector<std::string> header;
  int header_line = 0;
  while (std::getline(in, line)) {
    ++line_no;
    // A UTF-8 byte-order mark (spreadsheet exports) is not part of the first column's name.
    if (line_no == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    header = split_cells(t);
    header_line = line_no;
    break;
  }
  if (header.empty()) throw ConfigError(source + ": no header row (the file has no data)");
  for (std::size_t i = 0; i < header.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (!header[i].empty() && header[i] == header[j]) {
        throw ConfigError(source + ":" + std::to_string(header_line) + ": column '" + header[i] +
                          "' appears twice in the header");
      }
    }
  }
  auto find = [&](const std::string& name, bool required) -> int {
    if (name.empty()) return -1;
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    if (!required) return -1;
    std::string have;
    for (const auto& h : header) have += (have.empty() ? "" : ", ") + h;
    throw ConfigError(source + ":" + std::to_string(header_line) + ": missing column '" + name +
                      "' (header has: " + have + ")");
  };
  struct Column {
    std::string name;
    int index;
    std::vector<double>* out;
  };
  const std::vector<Column> cols = {
      {columns.time, find(columns.time, true), &log.time_s},
      {columns.roll_cmd, find(columns.roll_cmd, true), &log.roll_cmd_rad},
      {columns.roll, find(columns.roll, true), &log.roll_rad},
      {columns.pitch_cmd, find(columns.pitch_cmd, true), &log.pitch_cmd_rad},
      {columns.pitch, find(columns.pitch, true), &log.pitch_rad},
      {columns.yaw_rate_cmd, find(columns.yaw_rate_cmd, false), &log.yaw_rate_cmd_radps},
      {columns.thrust, find(columns.thrust, false), &log.thrust_n},
  };
  int last_data_line = header_line;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string> cells = split_cells(t);
    const std::string where = source + ":" + std::to_string(line_no) + ": ";
    if (cells.size() != header.size()) {
      throw ConfigError(where + "row has " + std::to_string(cells.size()) +
                        " cells, the header has " + std::to_string(header.size()));
    }
    for (const Column& c : cols) {
      if (c.index < 0) continue;
      const std::string& cell = cells[static_cast<std::size_t>(c.index)];
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(cell.c_str(), &end);
      if (cell.empty() || end != cell.c_str() + cell.size() || errno == ERANGE) {
        throw ConfigError(where + "column '" + c.name + "': '" + cell + "' is not a number");
      }
      if (std::isnan(v)) throw ConfigError(where + "column '" + c.name + "' is NaN");
      if (!std::isfinite(v)) throw ConfigError(where + "column '" + c.name + "' is infinite");
      c.out->push_back(v * unit_scale(c.name));
    }
    const std::size_t n = log.time_s.size();
    if (n >= 2 && !(log.time_s[n - 1] > log.time_s[n - 2])) {
      throw ConfigError(where + "time " + format_number(log.time_s[n - 1]) +
                        " is not after the previous " + format_number(log.time_s[n - 2]) +
                        " (time must increase strictly)");
    }
    last_data_line = line_no;
  }
  if (log.size() < kMinAttitudeLogSamples) {
    throw ConfigError(source + ":" + std::to_string(last_data_line) +
                      ": log too short: " + std::to_string(log.size()) +
                      " data rows, need at least " + std::to_string(kMinAttitudeLogSamples));
  }
  log.validate();
  return log;
}

AttitudeLog load_attitude_log_csv(const std::string& path, const AttitudeLogColumns& columns) {
  return parse_attitude_log_csv(detail::read_text_file(path, "log file"), path, columns);
}

}  // namespace mavmpc
