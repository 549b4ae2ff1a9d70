#include "core/text_format.hpp"

#include <cstdarg>
#include <cstdio>

namespace mavmpc::detail {
namespace {

void append_v(std::string* out, const char* format, va_list args) {
  va_list measure;
  va_copy(measure, args);
  const int n = std::vsnprintf(nullptr, 0, format, measure);
  va_end(measure);
  if (n <= 0) return;
  const std::size_t old = out->size();
  out->resize(old + static_cast<std::size_t>(n) + 1);  // vsnprintf writes the terminating NUL
  std::vsnprintf(&(*out)[old], static_cast<std::size_t>(n) + 1, format, args);
  out->resize(old + static_cast<std::size_t>(n));
}

}  // namespace

void append_format(std::string* out, const char* format, ...) {
  va_list args;
  va_start(args, format);
  append_v(out, format, args);
  va_end(args);
}

std::string format_text(const char* format, ...) {
  std::string out;
  va_list args;
  va_start(args, format);
  append_v(&out, format, args);
  va_end(args);
  return out;
}

}  // namespace mavmpc::detail
