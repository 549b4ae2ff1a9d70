#include "core/text_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mavmpc/core/config_error.hpp"

namespace mavmpc::detail {

std::ifstream open_text_file(const std::string& path, const std::string& what,
                             std::uintmax_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  // The reason matters: "no such file" and "too many levels of symbolic links" need different
  // fixes.
  if (ec) throw ConfigError(path + ": cannot open " + what + ": " + ec.message());
  if (!fs::exists(st)) throw ConfigError(path + ": cannot open " + what + ": no such file");
  if (!fs::is_regular_file(st)) {
    throw ConfigError(path + ": cannot open " + what + ": not a regular file");
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw ConfigError(path + ": cannot open " + what + ": " + ec.message());
  if (size > max_bytes) {
    throw ConfigError(path + ": cannot open " + what + ": " + std::to_string(size) +
                      " bytes, more than the " + std::to_string(max_bytes >> 20) +
                      " MiB an input file may have");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open " + what + ": " + std::strerror(errno));
  return in;
}

std::string read_text_file(const std::string& path, const std::string& what,
                           std::uintmax_t max_bytes) {
  std::ifstream in = open_text_file(path, what, max_bytes);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace mavmpc::detail
