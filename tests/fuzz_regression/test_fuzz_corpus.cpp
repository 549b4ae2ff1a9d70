// Every input that once broke a loader (tests/data/fuzz/<target>/, found by the fuzzers of fuzz/)
// and every seed of the fuzzers goes through the fuzzers' own entry (fuzz/fuzz_entry.cpp): it
// must load or throw a ConfigError naming the source, quickly. So a fixed loader bug stays fixed
// in every build, not only in the fuzz build.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_entry.hpp"
#include "support/file_text.hpp"

namespace mavmpc {
namespace {

namespace fs = std::filesystem;
using fuzz::Target;

const fs::path kSource = MAVMPC_SOURCE_DIR;

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().filename().string()[0] != '.') out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The shipped files each target's fuzzer starts from (scripts/fuzz.sh uses the same folders).
std::vector<fs::path> seeds_of(Target t) {
  std::vector<fs::path> dirs = {kSource / "fuzz" / "seeds" / fuzz::target_name(t)};
  switch (t) {
    case Target::kVehicleYaml:
      dirs.push_back(kSource / "config" / "vehicles");
      break;
    case Target::kScenarioYaml:
      dirs.push_back(kSource / "config" / "scenarios");
      break;
    case Target::kTrajectoryCsv:
      dirs.push_back(kSource / "tests" / "data" / "trajectory");
      break;
    case Target::kSysidLog:
      dirs.push_back(kSource / "tests" / "data" / "sysid");
      break;
    case Target::kMavlinkStream:
    case Target::kDataflashLog:
    case Target::kUlogLog:
      break;  // fuzz/seeds/<target> only
  }
  std::vector<fs::path> out;
  for (const auto& d : dirs) {
    for (const auto& f : files_in(d)) out.push_back(f);
  }
  return out;
}

// Runs one input through the entry; a contract violation or a slow load fails the test.
fuzz::Outcome check(Target t, const fs::path& file) {
  const std::string text = test::file_text(file);
  const auto start = std::chrono::steady_clock::now();
  const fuzz::Outcome o = fuzz::run_one(t, text);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(o.problem.empty()) << file << ": " << o.problem;
  EXPECT_TRUE(o.loaded || !o.error.empty()) << file << ": neither loaded nor a ConfigError";
  // The fuzzers run with -timeout=10 on an instrumented build; the plain loaders are far faster.
  EXPECT_LT(seconds, 10.0) << file << ": loading took " << seconds << " s (a hang?)";
  return o;
}

class FuzzCorpus : public ::testing::TestWithParam<Target> {};

TEST_P(FuzzCorpus, EveryRegressionInputLoadsOrGivesAConfigError) {
  const Target t = GetParam();
  const fs::path dir = kSource / "tests" / "data" / "fuzz" / fuzz::target_name(t);
  const std::vector<fs::path> inputs = files_in(dir);
  // A target whose fuzzer has never broken its loader (so far: sysid_log) has nothing to replay.
  if (inputs.empty()) GTEST_SKIP() << dir << " holds no regression inputs";
  for (const fs::path& f : inputs) check(t, f);
}

TEST_P(FuzzCorpus, SeedsAreValid) {
  // The seeds are meant to load (except the test data that shows one error): a seed that fails
  // early would leave the fuzzer exploring only the error paths.
  const Target t = GetParam();
  const std::vector<fs::path> seeds = seeds_of(t);
  ASSERT_FALSE(seeds.empty());
  int loaded = 0;
  for (const fs::path& f : seeds) {
    const fuzz::Outcome o = check(t, f);
    const bool meant_bad = f.filename().string().rfind("bad_", 0) == 0;
    EXPECT_EQ(o.loaded, !meant_bad) << f << ": " << o.error;
    loaded += o.loaded ? 1 : 0;
  }
  EXPECT_GE(loaded, 1);
}

INSTANTIATE_TEST_SUITE_P(Loaders, FuzzCorpus, ::testing::ValuesIn(fuzz::all_targets()),
                         [](const ::testing::TestParamInfo<Target>& info) {
                           return std::string(fuzz::target_name(info.param));
                         });

TEST(FuzzEntry, NamesRoundTrip) {
  for (Target t : fuzz::all_targets()) {
    ASSERT_TRUE(fuzz::target_from_name(fuzz::target_name(t)).has_value());
    EXPECT_EQ(*fuzz::target_from_name(fuzz::target_name(t)), t);
  }
  EXPECT_FALSE(fuzz::target_from_name("nope").has_value());
}

TEST(FuzzEntry, AConfigErrorIsAnErrorNotAProblem) {
  const fuzz::Outcome o = fuzz::run_one(Target::kTrajectoryCsv, "t,x,y\n0,1,2\n");
  EXPECT_FALSE(o.loaded);
  EXPECT_TRUE(o.problem.empty()) << o.problem;
  EXPECT_NE(o.error.find("fuzz_input.csv"), std::string::npos) << o.error;
  EXPECT_NE(o.error.find("missing required column 'z'"), std::string::npos) << o.error;
}

}  // namespace
}  // namespace mavmpc
