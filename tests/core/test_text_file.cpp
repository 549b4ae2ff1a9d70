// The loaders' file reader: whole regular files only, with a clear error for anything else.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/text_file.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/model/vehicle_params.hpp"
#include "mavmpc/sysid/attitude_log.hpp"
#include "mavmpc/trajectory/csv_trajectory.hpp"

namespace mavmpc {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

std::string error_of(const std::string& path) {
  try {
    detail::read_text_file(path, "test file");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(TextFile, ReadsARegularFileWhole) {
  const auto path = std::filesystem::temp_directory_path() / "mavmpc_text_file_test.txt";
  {
    std::ofstream out(path, std::ios::binary);
    out << "a: 1\n\0b" << std::string(3, '\0') << "end";
  }
  const std::string text = detail::read_text_file(path.string(), "test file");
  EXPECT_EQ(text.size(), std::filesystem::file_size(path));
  EXPECT_EQ(text.substr(text.size() - 3), "end");
  std::filesystem::remove(path);
}

TEST(TextFile, RefusesMissingFilesDirectoriesAndDevices) {
  EXPECT_THAT(error_of("/nonexistent/x.yaml"),
              AllOf(HasSubstr("/nonexistent/x.yaml"), HasSubstr("cannot open test file")));
  EXPECT_THAT(error_of("/tmp"), AllOf(HasSubstr("/tmp"), HasSubstr("not a regular file")));
  // A device never ends (/dev/zero) or blocks (/dev/stdin): reading it must not even start.
  EXPECT_THAT(error_of("/dev/zero"), HasSubstr("not a regular file"));
  EXPECT_THAT(error_of("/dev/null"), HasSubstr("not a regular file"));
}

TEST(TextFile, EveryPathLoaderUsesIt) {
  EXPECT_THROW(load_vehicle_file("/dev/zero"), ConfigError);
  EXPECT_THROW(CsvTrajectory("/dev/zero"), ConfigError);
  EXPECT_THROW(load_attitude_log_csv("/dev/zero"), ConfigError);
  try {
    CsvTrajectory traj("/dev/zero");
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("/dev/zero"), HasSubstr("not a regular file")));
  }
}

}  // namespace
}  // namespace mavmpc
