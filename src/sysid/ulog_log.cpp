#include "mavmpc/sysid/ulog_log.hpp"

#include <cstdio>
#include <map>
#include <string_view>
#include <unordered_set>

#include "mavmpc/core/config_error.hpp"
#include "sysid/little_endian.hpp"
#include "sysid/log_text.hpp"

namespace mavmpc {
namespace {

using detail::printable;
using detail::read_le;

constexpr unsigned char kMagic[7] = {'U', 'L', 'o', 'g', 0x01, 0x12, 0x35};
constexpr std::size_t kFileHeaderBytes = 16;
constexpr std::size_t kMessageHeaderBytes = 3;
// A data message's body is a uint16 msg_id and the data, inside a uint16-sized message.
constexpr std::size_t kMaxDataBytes = 0xFFFF - 2;
// Nested formats deeper than this are refused (PX4's go three or four levels deep).
constexpr int kMaxNesting = 32;

/// Bytes of a basic ULog type, 0 if name is not one.
std::size_t basic_type_bytes(std::string_view t) {
  if (t == "int8_t" || t == "uint8_t" || t == "bool" || t == "char") return 1;
  if (t == "int16_t" || t == "uint16_t") return 2;
  if (t == "int32_t" || t == "uint32_t" || t == "float") return 4;
  if (t == "int64_t" || t == "uint64_t" || t == "double") return 8;
  return 0;
}

std::string type_name(unsigned char t) {
  if (t >= 0x20 && t < 0x7f) return std::string("'") + static_cast<char>(t) + "'";
  return "type " + std::to_string(t);
}

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

bool in_definitions_section(unsigned char t) {
  return t == 'B' || t == 'F' || t == 'I' || t == 'M' || t == 'P' || t == 'Q';
}

}  // namespace

const UlogField* UlogFormat::field(std::string_view wanted) const {
  for (const UlogField& f : fields) {
    if (f.name == wanted) return &f;
  }
  return nullptr;
}

bool UlogData::has(const UlogField& field, std::size_t index) const {
  return field.basic && index < field.count &&
         field.offset + (index + 1) * field.element_size <= size_;
}

double UlogData::number(const UlogField& field, std::size_t index) const {
  const unsigned char* p = data_ + field.offset + index * field.element_size;
  const std::string_view t = field.type;
  if (t == "float") return read_le<float>(p);
  if (t == "double") return read_le<double>(p);
  if (t == "int8_t") return read_le<std::int8_t>(p);
  if (t == "uint8_t" || t == "bool" || t == "char") return read_le<std::uint8_t>(p);
  if (t == "int16_t") return read_le<std::int16_t>(p);
  if (t == "uint16_t") return read_le<std::uint16_t>(p);
  if (t == "int32_t") return read_le<std::int32_t>(p);
  if (t == "uint32_t") return read_le<std::uint32_t>(p);
  if (t == "int64_t") return static_cast<double>(read_le<std::int64_t>(p));
  if (t == "uint64_t") return static_cast<double>(read_le<std::uint64_t>(p));
  return 0.0;
}

std::uint64_t UlogData::unsigned_integer(const UlogField& field) const {
  return detail::read_le_bits(data_ + field.offset, field.element_size);
}

UlogLog::UlogLog(std::string bytes, std::string source)
    : bytes_(std::move(bytes)), source_(std::move(source)) {
  const auto* data = reinterpret_cast<const unsigned char*>(bytes_.data());
  if (bytes_.size() < kFileHeaderBytes) {
    throw ConfigError(source_ + ": byte 0: " + std::to_string(bytes_.size()) +
                      " bytes, shorter than the 16-byte ULog header");
  }
  for (std::size_t i = 0; i < sizeof(kMagic); ++i) {
    if (data[i] != kMagic[i]) {
      throw ConfigError(source_ + ": byte " + std::to_string(i) +
                        ": not a ULog file (wrong magic; expected \"ULog\" 01 12 35)");
    }
  }
  version_ = data[7];
  if (version_ > 1) {
    throw ConfigError(source_ + ": byte 7: ULog version " + std::to_string(version_) +
                      ", this reader knows versions 0 and 1");
  }
  start_timestamp_us_ = read_le<std::uint64_t>(data + 8);
  scan();
}

// Frames the messages after the file header, calling on_message(type, body, size, offset) for
// each. With appended data the file is read in pieces: from the header to the first appended
// offset, then from each offset to the next, and a message must end inside its piece.
template <class OnMessage>
void UlogLog::walk(OnMessage&& on_message) const {
  const auto* data = reinterpret_cast<const unsigned char*>(bytes_.data());
  const std::size_t size = bytes_.size();
  std::size_t pos = kFileHeaderBytes;
  std::size_t piece = 0;
  while (pos < size) {
    const std::size_t end = piece < appended_offsets_.size()
                                ? static_cast<std::size_t>(appended_offsets_[piece])
                                : size;
    if (pos == end) {
      ++piece;
      continue;
    }
    const auto at = [&] { return source_ + ": byte " + std::to_string(pos) + ": "; };
    if (end - pos < kMessageHeaderBytes) {
      throw ConfigError(at() + "the " + (end == size ? "file" : "appended-data piece") +
                        " ends inside a message header (" + std::to_string(end - pos) +
                        " of 3 bytes)");
    }
    const std::size_t body_size = read_le<std::uint16_t>(data + pos);
    const unsigned char type = data[pos + 2];
    if (end - pos - kMessageHeaderBytes < body_size) {
      throw ConfigError(at() + "message " + type_name(type) + " of " + std::to_string(body_size) +
                        " bytes is cut off by the end of the " +
                        (end == size
                             ? "file (truncated)"
                             : "piece before appended data at byte " + std::to_string(end)));
    }
    on_message(type, data + pos + kMessageHeaderBytes, body_size, pos);
    pos += kMessageHeaderBytes + body_size;
  }
}

void UlogLog::add_format(const unsigned char* body, std::size_t size, std::size_t offset) {
  const std::string_view text(reinterpret_cast<const char*>(body), size);
  const std::string at = source_ + ": byte " + std::to_string(offset) + ": format message: ";
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos || colon == 0) {
    throw ConfigError(at + "'" + printable(text) + "' is not \"name:type field;...\"");
  }
  UlogFormat f;
  f.name = std::string(text.substr(0, colon));
  f.offset = offset;
  // A name defined twice is found when the formats are resolved (a map there: one check per
  // format, not one per pair, which a crafted log of a million formats would make minutes long).
  std::unordered_set<std::string_view> field_names;
  std::size_t start = colon + 1;
  while (start < text.size()) {
    std::size_t semi = text.find(';', start);
    if (semi == std::string_view::npos) semi = text.size();
    const std::string_view item = text.substr(start, semi - start);
    start = semi + 1;
    if (item.empty()) continue;
    const std::size_t space = item.find(' ');
    const std::string what =
        at + "format '" + printable(f.name) + "', field '" + printable(item) + "': ";
    if (space == std::string_view::npos || space == 0 || space + 1 == item.size()) {
      throw ConfigError(what + "expected \"type name\"");
    }
    UlogField field;
    std::string_view type = item.substr(0, space);
    field.name = std::string(item.substr(space + 1));
    const std::size_t bracket = type.find('[');
    if (bracket != std::string_view::npos) {
      if (type.back() != ']' || bracket == 0 || bracket + 2 >= type.size()) {
        throw ConfigError(what + "malformed array type");
      }
      std::size_t n = 0;
      for (char c : type.substr(bracket + 1, type.size() - bracket - 2)) {
        if (c < '0' || c > '9') throw ConfigError(what + "malformed array length");
        n = n * 10 + static_cast<std::size_t>(c - '0');
        if (n > kMaxDataBytes) throw ConfigError(what + "array longer than a message can hold");
      }
      if (n == 0) throw ConfigError(what + "array of 0 elements");
      field.count = n;
      type = type.substr(0, bracket);
    }
    field.type = std::string(type);
    if (!field_names.insert(item.substr(space + 1)).second) {
      throw ConfigError(what + "duplicated field name");
    }
    f.fields.push_back(std::move(field));
  }
  if (f.fields.empty()) throw ConfigError(at + "format '" + printable(f.name) + "' has no field");
  formats_.push_back(std::move(f));
}

void UlogLog::resolve_formats() {
  std::map<std::string, std::size_t, std::less<>> index;
  for (std::size_t i = 0; i < formats_.size(); ++i) {
    const auto [first, added] = index.emplace(formats_[i].name, i);
    if (!added) {
      throw ConfigError(source_ + ": byte " + std::to_string(formats_[i].offset) +
                        ": format message: format '" + printable(formats_[i].name) +
                        "' defined twice (first at byte " +
                        std::to_string(formats_[first->second].offset) + ")");
    }
  }
  std::vector<int> state(formats_.size(), 0);  // 0 unresolved, 1 in progress, 2 resolved
  std::function<void(std::size_t, int)> resolve = [&](std::size_t i, int depth) {
    UlogFormat& f = formats_[i];
    const std::string at =
        source_ + ": byte " + std::to_string(f.offset) + ": format '" + printable(f.name) + "': ";
    if (state[i] == 2) return;
    if (state[i] == 1) throw ConfigError(at + "contains itself (recursive nested types)");
    if (depth > kMaxNesting) {
      throw ConfigError(at + "nested more than " + std::to_string(kMaxNesting) + " levels deep");
    }
    state[i] = 1;
    std::size_t offset = 0;
    for (UlogField& field : f.fields) {
      field.element_size = basic_type_bytes(field.type);
      field.basic = field.element_size > 0;
      if (!field.basic) {
        const auto it = index.find(field.type);
        if (it == index.end()) {
          throw ConfigError(at + "field '" + printable(field.name) + "' has type '" +
                            printable(field.type) +
                            "', which is neither a basic type nor a format");
        }
        resolve(it->second, depth + 1);
        field.element_size = formats_[it->second].size;
      }
      field.size = field.element_size * field.count;
      field.offset = offset;
      offset += field.size;
      if (offset > kMaxDataBytes) {
        throw ConfigError(at + "larger than a message can hold (" + std::to_string(kMaxDataBytes) +
                          " bytes)");
      }
    }
    f.size = offset;
    const UlogField& last = f.fields.back();
    f.trailing_padding = starts_with(last.name, "_padding") ? last.size : 0;
    state[i] = 2;
  };
  for (std::size_t i = 0; i < formats_.size(); ++i) resolve(i, 0);
}

void UlogLog::scan() {
  bool definitions = true;
  bool first = true;
  std::map<std::string, std::size_t, std::less<>> format_index;
  std::map<std::string, double, std::less<>> parameters;
  std::vector<int> subscription_of_id(0x10000, -1);  // msg_id -> subscription, -1 if none
  walk([&](unsigned char type, const unsigned char* body, std::size_t size, std::size_t offset) {
    const auto at = [&] {
      return source_ + ": byte " + std::to_string(offset) + ": message " + type_name(type) + ": ";
    };
    const auto need = [&](std::size_t n, const char* what) {
      if (size < n) {
        throw ConfigError(at() + std::to_string(size) + " bytes, shorter than its " + what + " (" +
                          std::to_string(n) + " bytes)");
      }
    };
    if (definitions && !in_definitions_section(type)) {
      definitions = false;
      resolve_formats();
      for (std::size_t i = 0; i < formats_.size(); ++i) format_index.emplace(formats_[i].name, i);
    }
    const bool was_first = first;
    first = false;
    switch (type) {
      case 'B': {
        if (!was_first) throw ConfigError(at() + "flag bits must be the first message");
        need(40, "flags and appended offsets");
        if ((body[8] & ~1u) != 0) {
          throw ConfigError(at() + "unknown incompatible flag set in byte 0 (" +
                            std::to_string(body[8]) + "): cannot read this log");
        }
        for (int i = 1; i < 8; ++i) {
          if (body[8 + i] != 0) {
            throw ConfigError(at() + "unknown incompatible flag set in byte " + std::to_string(i) +
                              ": cannot read this log");
          }
        }
        if ((body[8] & 1u) != 0) {
          std::uint64_t previous = offset + kMessageHeaderBytes + size;
          for (int i = 0; i < 3; ++i) {
            const std::uint64_t o = read_le<std::uint64_t>(body + 16 + 8 * i);
            if (o == 0) continue;
            if (o < previous || o > bytes_.size()) {
              throw ConfigError(at() + "appended-data offset " + std::to_string(o) +
                                " is outside the file or not after the previous one");
            }
            appended_offsets_.push_back(o);
            previous = o;
          }
        }
        break;
      }
      case 'F':
        if (!definitions) throw ConfigError(at() + "format definition in the data section");
        add_format(body, size, offset);
        break;
      case 'I':
      case 'P': {
        need(1, "key length");
        const std::size_t key_len = body[0];
        need(1 + key_len, "key");
        if (type == 'P') {
          const std::string_view key(reinterpret_cast<const char*>(body + 1), key_len);
          const std::size_t space = key.find(' ');
          const std::string_view ptype = key.substr(0, space);
          if (space == std::string_view::npos || (ptype != "float" && ptype != "int32_t")) {
            throw ConfigError(at() + "parameter '" + printable(key) +
                              "' is not \"float NAME\" or \"int32_t NAME\"");
          }
          if (size != 1 + key_len + 4) {
            throw ConfigError(at() + "parameter '" + printable(key) + "' has " +
                              std::to_string(size - 1 - key_len) + " value bytes, expected 4");
          }
          const unsigned char* v = body + 1 + key_len;
          const double value = ptype == "float" ? static_cast<double>(read_le<float>(v))
                                                : static_cast<double>(read_le<std::int32_t>(v));
          parameters.insert_or_assign(std::string(key.substr(space + 1)), value);
        }
        break;
      }
      case 'M':
        need(2, "continuation flag and key length");
        need(2 + static_cast<std::size_t>(body[1]), "key");
        break;
      case 'Q':
        need(2, "default types and key length");
        need(2 + static_cast<std::size_t>(body[1]), "key");
        break;
      case 'A': {
        need(4, "multi_id, msg_id and a name");
        UlogSubscription s;
        s.multi_id = body[0];
        s.msg_id = read_le<std::uint16_t>(body + 1);
        s.message_name = std::string(reinterpret_cast<const char*>(body + 3), size - 3);
        s.offset = offset;
        const auto it = format_index.find(s.message_name);
        if (it == format_index.end()) {
          throw ConfigError(at() + "subscription to '" + printable(s.message_name) +
                            "', which no format defines");
        }
        s.format = it->second;
        int& slot = subscription_of_id[s.msg_id];
        if (slot >= 0) {
          throw ConfigError(at() + "msg_id " + std::to_string(s.msg_id) + " is already '" +
                            subscriptions_[static_cast<std::size_t>(slot)].message_name + "'");
        }
        slot = static_cast<int>(subscriptions_.size());
        subscriptions_.push_back(std::move(s));
        break;
      }
      case 'R':
        need(2, "msg_id");
        subscription_of_id[read_le<std::uint16_t>(body)] = -1;
        break;
      case 'D': {
        need(2, "msg_id");
        const std::uint16_t id = read_le<std::uint16_t>(body);
        const int sub = subscription_of_id[id];
        if (sub < 0) {
          throw ConfigError(at() + "data of msg_id " + std::to_string(id) +
                            ", which no subscription declares");
        }
        const UlogSubscription& s = subscriptions_[static_cast<std::size_t>(sub)];
        const UlogFormat& f = formats_[s.format];
        const std::size_t n = size - 2;
        if (n != f.size && n != f.size - f.trailing_padding) {
          throw ConfigError(at() + "data of '" + s.message_name + "' has " + std::to_string(n) +
                            " bytes, its format has " + std::to_string(f.size) +
                            (f.trailing_padding
                                 ? " (" + std::to_string(f.size - f.trailing_padding) +
                                       " without the trailing padding)"
                                 : std::string()));
        }
        ++data_message_count_;
        break;
      }
      case 'L':
        need(9, "level and timestamp");
        break;
      case 'C':
        need(11, "level, tag and timestamp");
        break;
      case 'S':
        need(8, "sync magic");
        break;
      case 'O':
        need(2, "duration");
        break;
      default:
        break;  // an unknown message type is skipped (the specification allows it)
    }
  });
  if (definitions) resolve_formats();
  parameters_.assign(parameters.begin(), parameters.end());
}

const UlogFormat* UlogLog::find_format(std::string_view name) const {
  for (const UlogFormat& f : formats_) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

const UlogSubscription* UlogLog::find_subscription(std::string_view name, int multi_id) const {
  for (const UlogSubscription& s : subscriptions_) {
    if (s.message_name == name && s.multi_id == multi_id) return &s;
  }
  return nullptr;
}

std::optional<double> UlogLog::parameter(std::string_view name) const {
  for (const auto& [key, value] : parameters_) {
    if (key == name) return value;
  }
  return std::nullopt;
}

void UlogLog::for_each_data(const std::function<void(const UlogData&)>& fn) const {
  // The scan checked every message; this walk only follows the subscriptions as they come.
  std::vector<int> of_id(0x10000, -1);
  std::size_t next_subscription = 0;
  walk([&](unsigned char type, const unsigned char* body, std::size_t size, std::size_t offset) {
    if (type == 'A') {
      of_id[read_le<std::uint16_t>(body + 1)] = static_cast<int>(next_subscription++);
    } else if (type == 'R') {
      of_id[read_le<std::uint16_t>(body)] = -1;
    } else if (type == 'D') {
      const int sub = of_id[read_le<std::uint16_t>(body)];
      fn(UlogData(subscriptions_[static_cast<std::size_t>(sub)], body + 2, size - 2, offset));
    }
  });
}

}  // namespace mavmpc
