#pragma once
// Test-only writer of ArduPilot DataFlash logs, from LogStructure.h's description of the format:
// each record is 0xA3 0x95, the message type and the packed little-endian columns; FMT records
// (type 128, "BBnNZ": Type, Length, Name, Format, Columns) declare each type before its records.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace mavmpc::test {

class DataflashWriter {
 public:
  using Value = std::variant<double, std::string>;

  DataflashWriter() { format(128, "FMT", "BBnNZ", "Type,Length,Name,Format,Columns"); }

  /// Writes the FMT record of a type (its length from the format characters).
  void format(int type, const std::string& name, const std::string& chars,
              const std::string& columns) {
    formats_[type] = chars;
    std::size_t length = 3;
    for (char c : chars) length += bytes_of(c);
    record(128, {double(type), double(length), name, chars, columns});
  }

  /// Writes one record; numbers for numeric columns (c, C, e, E: the value before the x100),
  /// strings for n, N, Z.
  void record(int type, const std::vector<Value>& values) {
    const std::string& chars = formats_.at(type);
    if (values.size() != chars.size()) throw std::logic_error("wrong number of values");
    bytes_ += '\xA3';
    bytes_ += '\x95';
    bytes_ += static_cast<char>(type);
    for (std::size_t i = 0; i < chars.size(); ++i) put(chars[i], values[i]);
  }

  const std::string& bytes() const { return bytes_; }
  std::string& mutable_bytes() { return bytes_; }

 private:
  static std::size_t bytes_of(char c) {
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
      case 'a':
        return 64;
      default:
        throw std::logic_error(std::string("unknown format character ") + c);
    }
  }

  template <class T>
  void put_le(T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));  // the test hosts are little-endian, as the format is
    bytes_.append(reinterpret_cast<const char*>(b), sizeof(T));
  }

  void put(char c, const Value& value) {
    if (c == 'n' || c == 'N' || c == 'Z') {
      std::string s = std::get<std::string>(value);
      s.resize(bytes_of(c), '\0');
      bytes_ += s;
      return;
    }
    const double v = std::get<double>(value);
    switch (c) {
      case 'b':
        put_le(static_cast<std::int8_t>(v));
        break;
      case 'B':
      case 'M':
        put_le(static_cast<std::uint8_t>(v));
        break;
      case 'h':
        put_le(static_cast<std::int16_t>(v));
        break;
      case 'H':
        put_le(static_cast<std::uint16_t>(v));
        break;
      case 'i':
        put_le(static_cast<std::int32_t>(v));
        break;
      case 'I':
        put_le(static_cast<std::uint32_t>(v));
        break;
      case 'f':
        put_le(static_cast<float>(v));
        break;
      case 'd':
        put_le(v);
        break;
      case 'c':
        put_le(static_cast<std::int16_t>(std::lround(v * 100.0)));
        break;
      case 'C':
        put_le(static_cast<std::uint16_t>(std::lround(v * 100.0)));
        break;
      case 'e':
        put_le(static_cast<std::int32_t>(std::lround(v * 100.0)));
        break;
      case 'E':
        put_le(static_cast<std::uint32_t>(std::lround(v * 100.0)));
        break;
      case 'q':
        put_le(static_cast<std::int64_t>(v));
        break;
      case 'Q':
        put_le(static_cast<std::uint64_t>(v));
        break;
      default:
        throw std::logic_error(std::string("cannot write format character ") + c);
    }
  }

  std::map<int, std::string> formats_;
  std::string bytes_;
};

}  // namespace mavmpc::test
