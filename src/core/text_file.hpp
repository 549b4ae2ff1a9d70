#pragma once
// Private helper for the file loaders: reads a whole input file, refusing what is not one.

#include <cstdint>
#include <fstream>
#include <string>

namespace mavmpc::detail {

/// Largest input file the loaders read [bytes] (64 MiB; the shipped files are a few kB).
constexpr std::uintmax_t kMaxTextFileBytes = 64u << 20;

/// Reads the regular file at path. Throws ConfigError "<path>: cannot open <what>" if it does
/// not exist or cannot be read, and also for a path that is not a regular file (a directory, or
/// a device such as /dev/zero or /dev/stdin, which would never end or block) or a file larger
/// than max_bytes (default kMaxTextFileBytes).
std::string read_text_file(const std::string& path, const std::string& what,
                           std::uintmax_t max_bytes = kMaxTextFileBytes);

/// The same checks, then the open file for a loader that streams it.
std::ifstream open_text_file(const std::string& path, const std::string& what,
                             std::uintmax_t max_bytes = kMaxTextFileBytes);

}  // namespace mavmpc::detail
