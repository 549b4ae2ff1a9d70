#pragma once
/// \file Reader of ArduPilot's DataFlash logs (`.BIN`), written from the format's own
/// self-description: every record starts with the bytes 0xA3 0x95 and a message type; FMT records
/// (type 128) declare each type's name, length, column types and column names; FMTU records give
/// each column's unit and multiplier ids, which UNIT and MULT records resolve.
///
/// The reader checks the whole file when it is constructed and keeps only the formats, units and
/// multipliers; for_each_record() then walks the records again, handing each one to the caller as
/// a view into the file's bytes (no allocation per record).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace mavmpc {

/// One message type, as its FMT record (and FMTU record, if any) declares it.
struct DataflashFormat {
  int type = -1;                     ///< message type id, 0..255
  std::size_t length = 0;            ///< record length in bytes, the 3 header bytes included
  std::string name;                  ///< e.g. "ATT"
  std::string format;                ///< one of LogStructure.h's format characters per column
  std::vector<std::string> columns;  ///< column names
  std::vector<std::size_t> offsets;  ///< byte offset of each column after the 3 header bytes
  /// Every format character is known and their sizes add up to the length; records of other
  /// types are framed by their length and skipped, and their columns cannot be read.
  bool decodable = false;
  std::size_t fmt_offset = 0;   ///< byte offset of the FMT record in the file
  std::string unit_ids;         ///< FMTU unit id per column; empty without FMTU
  std::string multiplier_ids;   ///< FMTU multiplier id per column; empty without FMTU
  std::size_t fmtu_offset = 0;  ///< byte offset of the FMTU record (if any)

  /// Index of the column called name, or -1.
  int column(std::string_view name) const;
};

/// What a column must measure, for DataflashLog::si_scale.
enum class DataflashQuantity {
  kAngle,          ///< logged in deg, degheading or rad; converted to rad
  kTime,           ///< logged in s (with its multiplier, e.g. 1e-6 for TimeUS); converted to s
  kDimensionless,  ///< no unit (e.g. a normalised throttle)
};

/// One record, valid only during the for_each_record callback.
class DataflashRecord {
 public:
  DataflashRecord(const DataflashFormat& format, const unsigned char* payload, std::size_t offset)
      : format_(&format), payload_(payload), offset_(offset) {}
  const DataflashFormat& format() const { return *format_; }
  /// Byte offset of the record's first header byte in the file.
  std::size_t offset() const { return offset_; }
  /// A numeric column as stored, with the scale its format character implies (c, C, e, E: 0.01;
  /// L: 1e-7); the FMTU multiplier is not applied (see DataflashLog::si_scale). The column must
  /// be numeric and the format decodable (checked by the caller through column_is_numeric).
  double number(std::size_t column) const;
  /// A text column (n, N, Z) without its trailing NUL bytes.
  std::string_view text(std::size_t column) const;
  /// True if the column exists and is a number (not text, not the int16[32] array 'a').
  bool column_is_numeric(std::size_t column) const;

 private:
  const DataflashFormat* format_;
  const unsigned char* payload_;
  std::size_t offset_;
};

class DataflashLog {
 public:
  /// Checks the framing of every record. Throws ConfigError "<source>: byte <offset>: <problem>"
  /// naming the record (its type, and name once known) for: bytes that are not a record header,
  /// a record of a type no FMT record declared before it, an FMT record whose format and length
  /// disagree (or that redefines a type), an FMTU, UNIT or MULT record of a malformed or unknown
  /// kind, and a file with no whole record at all. A last record cut off by the end of the file is
  /// not an error: ArduPilot's own logs end so when logging stops (power cut, and SITL even after
  /// closing the log at disarm); the records before it are read and truncation_note() says so.
  DataflashLog(std::string bytes, std::string source);

  /// Empty, or "<source>: byte <offset>: the file ends inside record <NAME> (<n> of <length>
  /// bytes); the records before it are read" when the last record is cut off.
  const std::string& truncation_note() const { return truncation_note_; }

  const std::string& source() const { return source_; }
  std::size_t record_count() const { return record_count_; }
  /// The format called name, or nullptr if the log declares none.
  const DataflashFormat* find_format(std::string_view name) const;
  /// Calls fn for every record of a decodable format in file order (FMT records included).
  void for_each_record(const std::function<void(const DataflashRecord&)>& fn) const;

  /// Factor from a column's stored value (DataflashRecord::number) to SI, from its FMTU unit and
  /// multiplier. Throws ConfigError naming the log, the message, the column and the unit found if
  /// the format has no FMTU record, the unit is not one of the quantity's (deg, degheading or rad
  /// for an angle, s for time, none for dimensionless), or the multiplier is undefined.
  double si_scale(const DataflashFormat& format, std::size_t column,
                  DataflashQuantity quantity) const;
  /// "<source>: <NAME>.<column>" (or "<source>: byte <offset>: <NAME>") for error messages.
  std::string where(const DataflashFormat& format, std::size_t column) const;
  std::string where(const DataflashRecord& record) const;

 private:
  void scan();
  template <class OnRecord>
  void walk(OnRecord&& on_record) const;
  void truncated(std::size_t offset, const std::string& what, std::size_t have,
                 std::size_t need) const;

  std::string bytes_;
  std::string source_;
  std::vector<DataflashFormat> formats_;  // by type id; type -1 = undeclared
  std::string unit_labels_[256];          // UNIT: id -> label ("deg", "s", ...)
  bool unit_defined_[256] = {};
  double multipliers_[256] = {};  // MULT: id -> factor (0 = "no multiplier")
  bool multiplier_defined_[256] = {};
  std::size_t record_count_ = 0;
  mutable std::string truncation_note_;  // set by the first walk (the constructor's scan)
};

}  // namespace mavmpc
