#pragma once
// Private: bytes of a binary log shown in an error message (names, formats, keys), whatever they
// hold.
#include <cstdio>
#include <string>
#include <string_view>

namespace mavmpc::detail {

/// Printable ASCII as is, other bytes as \xNN; at most 80 bytes, then "...".
inline std::string printable(std::string_view s) {
  std::string out;
  for (char c : s.substr(0, 80)) {
    if (c >= 0x20 && c < 0x7f) {
      out += c;
    } else {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\x%02x", static_cast<unsigned char>(c));
      out += buf;
    }
  }
  if (s.size() > 80) out += "...";
  return out;
}

}  // namespace mavmpc::detail
