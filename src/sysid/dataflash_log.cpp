#include "mavmpc/sysid/dataflash_log.hpp"

#include <cmath>
#include <cstdio>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/core/types.hpp"
#include "sysid/little_endian.hpp"
#include "sysid/log_text.hpp"

namespace mavmpc {
namespace {

using detail::printable;
using detail::read_le;

constexpr unsigned char kHead1 = 0xA3;
constexpr unsigned char kHead2 = 0x95;
constexpr std::size_t kHeaderBytes = 3;
constexpr int kFmtType = 128;
// The FMT record describes itself: Type, Length (uint8), Name (char[4]), Format (char[16]),
// Columns (char[64]).
constexpr std::size_t kFmtLength = kHeaderBytes + 1 + 1 + 4 + 16 + 64;
constexpr const char* kFmtFormat = "BBnNZ";

/// Bytes of one column of format character c (LogStructure.h), 0 if c is unknown.
std::size_t column_bytes(char c) {
  switch (c) {
    case 'b':
    case 'B':
    case 'M':
      return 1;
    case 'h':
    case 'H':
    case 'c':
    case 'C':
      return 2;
    case 'i':
    case 'I':
    case 'f':
    case 'e':
    case 'E':
    case 'L':
    case 'n':
      return 4;
    case 'd':
    case 'q':
    case 'Q':
      return 8;
    case 'N':
      return 16;
    case 'Z':
      return 64;
    case 'a':
      return 64;  // int16_t[32]
    default:
      return 0;
  }
}

bool is_text(char c) { return c == 'n' || c == 'N' || c == 'Z'; }

std::string_view text_field(const unsigned char* p, std::size_t n) {
  std::size_t len = 0;
  while (len < n && p[len] != 0) ++len;
  return {reinterpret_cast<const char*>(p), len};
}

std::string hex_byte(unsigned char b) {
  char buf[8];
  std::snprintf(buf, sizeof(buf), "0x%02X", b);
  return buf;
}

std::vector<std::string> split_columns(std::string_view s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t comma = s.find(',', start);
    const std::size_t end = comma == std::string_view::npos ? s.size() : comma;
    out.emplace_back(s.substr(start, end - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (s.empty()) out.clear();
  return out;
}

/// The format of the FMT record itself, known before the file says it.
DataflashFormat fmt_of_fmt() {
  DataflashFormat f;
  f.type = kFmtType;
  f.length = kFmtLength;
  f.name = "FMT";
  f.format = kFmtFormat;
  f.columns = {"Type", "Length", "Name", "Format", "Columns"};
  f.offsets = {0, 1, 2, 6, 22};
  f.decodable = true;
  return f;
}

}  // namespace

int DataflashFormat::column(std::string_view wanted) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == wanted) return static_cast<int>(i);
  }
  return -1;
}

bool DataflashRecord::column_is_numeric(std::size_t column) const {
  return format_->decodable && column < format_->format.size() &&
         !is_text(format_->format[column]) && format_->format[column] != 'a';
}

double DataflashRecord::number(std::size_t column) const {
  const unsigned char* p = payload_ + format_->offsets[column];
  switch (format_->format[column]) {
    case 'b':
      return read_le<std::int8_t>(p);
    case 'B':
    case 'M':
      return read_le<std::uint8_t>(p);
    case 'h':
      return read_le<std::int16_t>(p);
    case 'H':
      return read_le<std::uint16_t>(p);
    case 'i':
      return read_le<std::int32_t>(p);
    case 'I':
      return read_le<std::uint32_t>(p);
    case 'f':
      return read_le<float>(p);
    case 'd':
      return read_le<double>(p);
    case 'c':
      return read_le<std::int16_t>(p) * 0.01;
    case 'C':
      return read_le<std::uint16_t>(p) * 0.01;
    case 'e':
      return read_le<std::int32_t>(p) * 0.01;
    case 'E':
      return read_le<std::uint32_t>(p) * 0.01;
    case 'L':
      return read_le<std::int32_t>(p) * 1e-7;
    case 'q':
      return static_cast<double>(read_le<std::int64_t>(p));
    case 'Q':
      return static_cast<double>(read_le<std::uint64_t>(p));
    default:
      return 0.0;  // not numeric: callers check column_is_numeric first
  }
}

std::string_view DataflashRecord::text(std::size_t column) const {
  if (!format_->decodable || column >= format_->format.size() ||
      !is_text(format_->format[column])) {
    return {};
  }
  return text_field(payload_ + format_->offsets[column], column_bytes(format_->format[column]));
}

// Frames the records of bytes one after the other, calling on_record(type, offset) for each
// (whole, inside the file) record; on_record may add formats (FMT records) as it goes.
template <class OnRecord>
void DataflashLog::walk(OnRecord&& on_record) const {
  const auto* data = reinterpret_cast<const unsigned char*>(bytes_.data());
  const std::size_t size = bytes_.size();
  std::size_t pos = 0;
  while (pos < size) {
    // Built only for an error: no allocation per record.
    const auto at = [&] { return source_ + ": byte " + std::to_string(pos) + ": "; };
    const std::size_t left = size - pos;
    if (data[pos] != kHead1 || (left >= 2 && data[pos + 1] != kHead2)) {
      throw ConfigError(at() + "expected a record header 0xA3 0x95, found " + hex_byte(data[pos]) +
                        (left >= 2 ? " " + hex_byte(data[pos + 1]) : std::string()) +
                        (pos == 0 ? " (not a DataFlash log)" : " (corrupt or not a record)"));
    }
    if (left < kHeaderBytes) {
      truncated(pos, "a record header", left, kHeaderBytes);
      return;
    }
    const int type = data[pos + 2];
    const DataflashFormat& f = formats_[static_cast<std::size_t>(type)];
    if (f.type < 0) {
      throw ConfigError(at() + "record of type " + std::to_string(type) +
                        ", which no FMT record declares before it");
    }
    if (left < f.length) {
      truncated(pos, "record " + f.name, left, f.length);
      return;
    }
    on_record(f, pos);
    pos += f.length;
  }
}

void DataflashLog::truncated(std::size_t offset, const std::string& what, std::size_t have,
                             std::size_t need) const {
  if (!truncation_note_.empty()) return;  // the scan saw it already
  truncation_note_ = source_ + ": byte " + std::to_string(offset) + ": the file ends inside " +
                     what + " (" + std::to_string(have) + " of " + std::to_string(need) +
                     " bytes); the records before it are read";
}

DataflashLog::DataflashLog(std::string bytes, std::string source)
    : bytes_(std::move(bytes)), source_(std::move(source)), formats_(256) {
  formats_[kFmtType] = fmt_of_fmt();
  scan();
}

void DataflashLog::scan() {
  const auto* data = reinterpret_cast<const unsigned char*>(bytes_.data());
  struct PendingUnits {
    int type;
    std::string units, multipliers;
    std::size_t offset;
  };
  std::vector<PendingUnits> pending;
  walk([&](const DataflashFormat& f, std::size_t pos) {
    ++record_count_;
    const unsigned char* p = data + pos + kHeaderBytes;
    if (f.type != kFmtType && f.name != "FMTU" && f.name != "UNIT" && f.name != "MULT") return;
    const std::string at = source_ + ": byte " + std::to_string(pos) + ": record " + f.name + ": ";
    if (f.type == kFmtType) {
      DataflashFormat nf;
      nf.type = p[0];
      nf.length = p[1];
      nf.name = std::string(text_field(p + 2, 4));
      nf.format = std::string(text_field(p + 6, 16));
      nf.columns = split_columns(text_field(p + 22, 64));
      nf.fmt_offset = pos;
      const std::string what = at + "type " + std::to_string(nf.type) + " '" + printable(nf.name) +
                               "' format '" + printable(nf.format) + "': ";
      if (nf.name.empty()) throw ConfigError(what + "empty message name");
      if (nf.length < kHeaderBytes) {
        throw ConfigError(what + "length " + std::to_string(nf.length) +
                          " is shorter than the 3-byte header");
      }
      std::size_t sum = 0;
      nf.decodable = true;
      for (char c : nf.format) {
        const std::size_t n = column_bytes(c);
        if (n == 0) nf.decodable = false;
        nf.offsets.push_back(sum);
        sum += n;
      }
      if (nf.decodable && kHeaderBytes + sum != nf.length) {
        throw ConfigError(what + "the columns add up to " + std::to_string(kHeaderBytes + sum) +
                          " bytes, the record says " + std::to_string(nf.length));
      }
      if (nf.decodable && nf.columns.size() != nf.format.size()) {
        throw ConfigError(what + std::to_string(nf.columns.size()) + " column names for " +
                          std::to_string(nf.format.size()) + " format characters");
      }
      DataflashFormat& slot = formats_[static_cast<std::size_t>(nf.type)];
      if (slot.type >= 0) {
        if (slot.name != nf.name || slot.format != nf.format || slot.length != nf.length ||
            slot.columns != nf.columns) {
          throw ConfigError(what + "redefines type " + std::to_string(nf.type) + " ('" +
                            printable(slot.name) + "' format '" + printable(slot.format) +
                            "', declared at byte " + std::to_string(slot.fmt_offset) + ")");
        }
        return;
      }
      slot = std::move(nf);
      return;
    }
    {
      const char* expected = f.name == "FMTU" ? "QBNN" : f.name == "UNIT" ? "QbZ" : "Qbd";
      if (f.format != expected) {
        throw ConfigError(at + "format '" + printable(f.format) + "', expected '" + expected +
                          "' (FMT record at byte " + std::to_string(f.fmt_offset) + ")");
      }
      const DataflashRecord r(f, p, pos);
      // Column 1 is an int8 id (UNIT, MULT: the char as signed) or a uint8 type (FMTU).
      const auto id = static_cast<unsigned char>(static_cast<int>(r.number(1)));
      if (f.name == "FMTU") {
        pending.push_back(
            {static_cast<int>(r.number(1)), std::string(r.text(2)), std::string(r.text(3)), pos});
      } else if (f.name == "UNIT") {
        unit_labels_[id] = std::string(r.text(2));
        unit_defined_[id] = true;
      } else {
        multipliers_[id] = r.number(2);
        multiplier_defined_[id] = true;
      }
    }
  });
  if (record_count_ == 0) {
    throw ConfigError(
        source_ + ": no whole DataFlash record" +
        (truncation_note_.empty() ? std::string(" (empty file)") : " (" + truncation_note_ + ")"));
  }
  for (PendingUnits& u : pending) {
    DataflashFormat& f = formats_[static_cast<std::size_t>(u.type)];
    const std::string at = source_ + ": byte " + std::to_string(u.offset) + ": record FMTU: ";
    if (f.type < 0) {
      throw ConfigError(at + "units of type " + std::to_string(u.type) +
                        ", which no FMT record declares");
    }
    f.unit_ids = std::move(u.units);
    f.multiplier_ids = std::move(u.multipliers);
    f.fmtu_offset = u.offset;
  }
}

const DataflashFormat* DataflashLog::find_format(std::string_view name) const {
  for (const DataflashFormat& f : formats_) {
    if (f.type >= 0 && f.name == name) return &f;
  }
  return nullptr;
}

void DataflashLog::for_each_record(const std::function<void(const DataflashRecord&)>& fn) const {
  const auto* data = reinterpret_cast<const unsigned char*>(bytes_.data());
  walk([&](const DataflashFormat& f, std::size_t pos) {
    if (f.decodable) fn(DataflashRecord(f, data + pos + kHeaderBytes, pos));
  });
}

std::string DataflashLog::where(const DataflashFormat& format, std::size_t column) const {
  return source_ + ": " + format.name + "." +
         (column < format.columns.size() ? format.columns[column] : std::to_string(column));
}

std::string DataflashLog::where(const DataflashRecord& record) const {
  return source_ + ": byte " + std::to_string(record.offset()) + ": record " + record.format().name;
}

double DataflashLog::si_scale(const DataflashFormat& format, std::size_t column,
                              DataflashQuantity quantity) const {
  const std::string at = where(format, column);
  if (format.unit_ids.empty()) {
    throw ConfigError(at + ": the log has no FMTU record for " + format.name +
                      ", so the column's unit is unknown");
  }
  if (column >= format.unit_ids.size() || column >= format.multiplier_ids.size()) {
    throw ConfigError(at + ": the FMTU record at byte " + std::to_string(format.fmtu_offset) +
                      " gives no unit for column " + std::to_string(column));
  }
  const auto unit_id = static_cast<unsigned char>(format.unit_ids[column]);
  const auto mult_id = static_cast<unsigned char>(format.multiplier_ids[column]);
  if (!unit_defined_[unit_id]) {
    throw ConfigError(at + ": unit id '" + printable(std::string(1, static_cast<char>(unit_id))) +
                      "' has no UNIT record");
  }
  const std::string& unit = unit_labels_[unit_id];
  double unit_to_si = 0.0;
  const char* allowed = "";
  switch (quantity) {
    case DataflashQuantity::kAngle:
      allowed = "deg, degheading or rad";
      // "degheading" is ArduPilot's unit of a yaw in [0, 360).
      unit_to_si = unit == "deg" || unit == "degheading" ? kPi / 180.0 : unit == "rad" ? 1.0 : 0.0;
      break;
    case DataflashQuantity::kTime:
      allowed = "s";
      unit_to_si = unit == "s" ? 1.0 : 0.0;
      break;
    case DataflashQuantity::kDimensionless:
      allowed = "no unit";
      unit_to_si = unit.empty() ? 1.0 : 0.0;
      break;
  }
  if (unit_to_si == 0.0) {
    throw ConfigError(at + ": logged in '" + printable(unit) + "', expected " + allowed);
  }
  // Format characters with their own scale (c, C, e, E, L) are already scaled by number(); the
  // FMTU multiplier then only restates it, as pymavlink's reader also treats it.
  const char c = format.format[column];
  if (c == 'c' || c == 'C' || c == 'e' || c == 'E' || c == 'L') return unit_to_si;
  if (!multiplier_defined_[mult_id]) {
    throw ConfigError(at + ": multiplier id '" +
                      printable(std::string(1, static_cast<char>(mult_id))) +
                      "' has no MULT record");
  }
  const double m = multipliers_[mult_id];
  if (!std::isfinite(m) || m < 0.0) {
    throw ConfigError(at + ": multiplier id '" +
                      printable(std::string(1, static_cast<char>(mult_id))) + "' is " +
                      format_number(m));
  }
  // MULT gives 0 for "no multiplier" ('-'); ArduPilot's '?' (unknown) is 1.
  return unit_to_si * (m == 0.0 ? 1.0 : m);
}

}  // namespace mavmpc
