#pragma once
// A file's bytes as a string ("" when it cannot be read: the test's own assertion says what was
// expected), for the tests that compare files with what the code writes.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace mavmpc::test {

inline std::string file_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace mavmpc::test
