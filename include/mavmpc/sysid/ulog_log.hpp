#pragma once
/// \file Reader of PX4's ULog files (`.ulg`), following PX4's "ULog File Format" specification: a
/// 16-byte header (magic "ULog" 0x01 0x12 0x35, version, start time), then messages of a 3-byte
/// header (uint16 size, uint8 type) and body: the definitions section (flag bits 'B', formats
/// 'F', information 'I' / 'M', parameters 'P' / 'Q') followed by the data section (subscriptions
/// 'A' / 'R', data 'D', log text 'L' / 'C', sync 'S', dropouts 'O', parameter changes 'P').
///
/// The reader checks the whole file when it is constructed and keeps the formats, the
/// subscriptions and the parameters; for_each_data() then walks the data messages again,
/// handing each one to the caller as a view into the file's bytes (no allocation per message).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mavmpc {

/// One field of a ULog format: a basic type or another format, possibly an array.
struct UlogField {
  std::string type;        ///< "float", "uint64_t", or a format's name; without "[n]"
  std::size_t count = 1;   ///< array length (1 for a scalar)
  std::string name;        ///< e.g. "q"
  std::size_t offset = 0;  ///< byte offset in the message's data (after the msg_id)
  std::size_t size = 0;    ///< bytes of the whole field (all elements)
  std::size_t element_size = 0;
  bool basic = false;  ///< a basic type (not a nested format)
};

/// A message format ('F'): "name:type field;type field;...".
struct UlogFormat {
  std::string name;
  std::vector<UlogField> fields;
  std::size_t size = 0;  ///< bytes of the whole message
  std::size_t trailing_padding =
      0;                   ///< bytes of a final "_padding..." field, which need not be logged
  std::size_t offset = 0;  ///< byte offset of the 'F' message in the file
  /// The field called name, or nullptr.
  const UlogField* field(std::string_view name) const;
};

/// A subscription ('A'): which format a data message's msg_id carries.
struct UlogSubscription {
  std::uint16_t msg_id = 0;
  std::uint8_t multi_id = 0;  ///< instance of the topic (0 for the first)
  std::string message_name;
  std::size_t format = 0;  ///< index into UlogLog::formats()
  std::size_t offset = 0;  ///< byte offset of the 'A' message
};

/// One data message, valid only during the for_each_data callback.
class UlogData {
 public:
  UlogData(const UlogSubscription& subscription, const unsigned char* data, std::size_t size,
           std::size_t offset)
      : subscription_(&subscription), data_(data), size_(size), offset_(offset) {}
  const UlogSubscription& subscription() const { return *subscription_; }
  /// Byte offset of the message's header in the file.
  std::size_t offset() const { return offset_; }
  /// True if element `index` of the basic field lies inside the logged bytes.
  bool has(const UlogField& field, std::size_t index = 0) const;
  /// Element `index` of a basic numeric field (bool and char as numbers); the caller checks
  /// has() first.
  double number(const UlogField& field, std::size_t index = 0) const;
  /// The uint64 field as an exact integer (e.g. timestamp [us]).
  std::uint64_t unsigned_integer(const UlogField& field) const;

 private:
  const UlogSubscription* subscription_;
  const unsigned char* data_;
  std::size_t size_;
  std::size_t offset_;
};

class UlogLog {
 public:
  /// Checks every message. Throws ConfigError "<source>: byte <offset>: <problem>" naming the
  /// message for: a wrong magic or a file shorter than the header, a message cut off by the end
  /// of the file (or by an appended-data offset), flag bits that are not the first message or
  /// set an incompatible flag this reader does not know, a malformed format (no ':', a field
  /// without a type or name, an unknown or recursive nested type, an array of 0 elements, a
  /// duplicated name), a parameter whose type is neither int32_t nor float or whose size is
  /// wrong, a subscription to an undefined format or of a msg_id already in use, a data message
  /// of a msg_id no subscription declares or whose size does not match its format, and any other
  /// message shorter than its fixed fields. Unknown message types are skipped, as the
  /// specification allows.
  UlogLog(std::string bytes, std::string source);

  const std::string& source() const { return source_; }
  std::uint8_t version() const { return version_; }
  std::uint64_t start_timestamp_us() const { return start_timestamp_us_; }
  const std::vector<UlogFormat>& formats() const { return formats_; }
  const UlogFormat* find_format(std::string_view name) const;
  /// The subscription of topic name (instance multi_id) or nullptr.
  const UlogSubscription* find_subscription(std::string_view name, int multi_id = 0) const;
  /// The last value of a parameter in the file (initial value, or the last change logged in the
  /// data section), or nothing.
  std::optional<double> parameter(std::string_view name) const;
  std::size_t data_message_count() const { return data_message_count_; }
  /// Calls fn for every data message in file order.
  void for_each_data(const std::function<void(const UlogData&)>& fn) const;

 private:
  template <class OnMessage>
  void walk(OnMessage&& on_message) const;
  void scan();
  void add_format(const unsigned char* body, std::size_t size, std::size_t offset);
  void resolve_formats();

  std::string bytes_;
  std::string source_;
  std::uint8_t version_ = 0;
  std::uint64_t start_timestamp_us_ = 0;
  std::vector<std::uint64_t> appended_offsets_;  // non-zero appended-data offsets, increasing
  std::vector<UlogFormat> formats_;
  std::vector<UlogSubscription> subscriptions_;
  std::vector<std::pair<std::string, double>> parameters_;
  std::size_t data_message_count_ = 0;
};

}  // namespace mavmpc
