#pragma once
// Private helper: printf-style formatting into a std::string that grows to fit, so no value,
// however long it prints (1e299 with "%.6f" is 307 characters), is ever cut.

#include <string>

namespace mavmpc::detail {

/// Appends the formatted text to *out.
void append_format(std::string* out, const char* format, ...) __attribute__((format(printf, 2, 3)));

/// The formatted text.
std::string format_text(const char* format, ...) __attribute__((format(printf, 1, 2)));

}  // namespace mavmpc::detail
