// Output directories one process at a time, files complete or absent.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/text_format.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/core/output_files.hpp"
#include "support/file_text.hpp"

namespace mavmpc {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("mavmpc_output_files_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

TEST(OutputDirectoryLock, SecondHolderIsRefusedNamingDirectoryAndHolder) {
  const fs::path dir = fresh_dir("lock");
  {
    const OutputDirectoryLock first(dir, "mavmpc run --seed 1");
    EXPECT_TRUE(fs::is_directory(dir));  // created
    try {
      const OutputDirectoryLock second(dir, "mavmpc run --seed 2");
      FAIL() << "the second lock was granted";
    } catch (const ConfigError& e) {
      EXPECT_THAT(std::string(e.what()), AllOf(HasSubstr(dir.string()), HasSubstr("in use by"),
                                               HasSubstr("pid " + std::to_string(::getpid())),
                                               HasSubstr("mavmpc run --seed 1")));
    }
  }
  // Released with the first: a new run may take the directory.
  EXPECT_NO_THROW(OutputDirectoryLock(dir, "mavmpc run --seed 3"));
  fs::remove_all(dir);
}

TEST(OutputDirectoryLock, RefusesAPathThatIsAFile) {
  const fs::path dir = fresh_dir("notdir");
  std::ofstream(dir.string()) << "x";
  EXPECT_THROW(OutputDirectoryLock(dir, "test"), ConfigError);
  fs::remove(dir);
}

TEST(OutputDirectoryLock, RemovesTemporariesOfAKilledWriter) {
  const fs::path dir = fresh_dir("stale");
  fs::create_directories(dir);
  std::ofstream(dir / ".log.csv.tmp.99999") << "cut";
  const OutputDirectoryLock lock(dir, "test");
  EXPECT_FALSE(fs::exists(dir / ".log.csv.tmp.99999"));
  fs::remove_all(dir);
}

TEST(AtomicFile, OldFileStaysWholeUntilCommitAndUncommittedLeavesNothing) {
  const fs::path dir = fresh_dir("atomic");
  fs::create_directories(dir);
  const fs::path target = dir / "results.json";
  write_file_atomically(target, "old\n");
  {
    AtomicFile f(target);
    f.stream() << "new, half written";
    EXPECT_EQ(test::file_text(target), "old\n");  // a reader still sees the whole old file
  }                                               // destroyed without commit: a killed writer
  EXPECT_EQ(test::file_text(target), "old\n");
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) entries += e.path() == target ? 0 : 1;
  EXPECT_EQ(entries, 0) << "the temporary was left behind";
  {
    AtomicFile f(target);
    f.stream() << "new\n";
    f.commit();
  }
  EXPECT_EQ(test::file_text(target), "new\n");
  fs::remove_all(dir);
}

TEST(AtomicFile, UnwritableDirectoryIsAnErrorNamingThePath) {
  try {
    write_file_atomically("/nonexistent_mavmpc_dir/results.json", "x");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("/nonexistent_mavmpc_dir/results.json"));
  }
}

TEST(RemoveOutputs, RemovesOnlyTheNamedEntries) {
  const fs::path dir = fresh_dir("remove");
  create_output_directory(dir / "runs", "test");
  fs::create_directories(dir / "runs" / "a");
  fs::create_directories(dir / "plots");  // empty: nothing to lose
  std::ofstream(dir / "report.md") << "stale";
  std::ofstream(dir / "runs" / "a" / "log.csv") << "stale";
  std::ofstream(dir / "mine.txt") << "user file";
  remove_outputs(dir, {"report.md", "runs", "plots"});
  EXPECT_FALSE(fs::exists(dir / "report.md"));
  EXPECT_FALSE(fs::exists(dir / "runs"));
  EXPECT_FALSE(fs::exists(dir / "plots"));
  EXPECT_TRUE(fs::exists(dir / "mine.txt"));
  fs::remove_all(dir);
}

TEST(RemoveOutputs, AFolderWithoutTheMarkerIsRefusedAndNothingIsRemoved) {
  const fs::path dir = fresh_dir("remove_foreign");
  fs::create_directories(dir / "runs");
  std::ofstream(dir / "report.md") << "stale";
  std::ofstream(dir / "runs" / "my_precious.txt") << "the user's";
  try {
    remove_outputs(dir, {"report.md", "runs"});
    FAIL() << "a folder mavmpc did not write was removed";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr((dir / "runs").string() + ": not removed"),
                                HasSubstr(kOutputMarkerName)));
  }
  EXPECT_EQ(test::file_text(dir / "runs" / "my_precious.txt"), "the user's");
  EXPECT_TRUE(fs::exists(dir / "report.md")) << "a refusal must leave everything as it was";
  fs::remove_all(dir);
}

TEST(OutputDirectoryLock, LeavesNoLockFileAndNoDirectoryItCreatedForNothing) {
  const fs::path parent = fresh_dir("lock_cleanup");
  fs::create_directories(parent);
  { const OutputDirectoryLock lock(parent / "new", "test"); }
  EXPECT_FALSE(fs::exists(parent / "new")) << "an empty directory the lock made was left";
  {
    const OutputDirectoryLock lock(parent / "used", "test");
    std::ofstream(lock.dir() / "log.csv") << "written";
  }
  EXPECT_TRUE(fs::exists(parent / "used" / "log.csv"));
  EXPECT_FALSE(fs::exists(parent / "used" / OutputDirectoryLock::kLockFileName));
  // A directory that was there stays, even empty; only the lock file goes.
  fs::create_directories(parent / "existing");
  { const OutputDirectoryLock lock(parent / "existing", "test"); }
  EXPECT_TRUE(fs::is_directory(parent / "existing"));
  EXPECT_TRUE(fs::is_empty(parent / "existing"));
  // A second holder is refused and leaves the first one's lock in place.
  {
    const OutputDirectoryLock first(parent / "held", "first");
    EXPECT_THROW(OutputDirectoryLock(parent / "held", "second"), ConfigError);
    EXPECT_TRUE(fs::exists(parent / "held" / OutputDirectoryLock::kLockFileName));
    EXPECT_THROW(OutputDirectoryLock(parent / "held", "third"), ConfigError);
  }
  fs::remove_all(parent);
}

TEST(TextFormat, NeverCutsALongValue) {
  const std::string s = detail::format_text("%.6f,%.6f", 1e299, -1.7e308);
  EXPECT_EQ(s.size(), 307u + 1u + 317u);  // as Python prints them: nothing cut
  EXPECT_EQ(s.back(), '0');
  std::string row = "x";
  detail::append_format(&row, ",%s", std::string(5000, 'a').c_str());
  EXPECT_EQ(row.size(), 5002u);
}

}  // namespace
}  // namespace mavmpc
