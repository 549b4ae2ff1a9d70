// libFuzzer target for one loader; MAVMPC_FUZZ_TARGET (set per executable in fuzz/CMakeLists.txt)
// names it. A contract violation found by the shared entry aborts, so libFuzzer keeps the input.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_entry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const mavmpc::fuzz::Target target = [] {
    const auto t = mavmpc::fuzz::target_from_name(MAVMPC_FUZZ_TARGET);
    if (!t) {
      std::fprintf(stderr, "unknown fuzz target '%s'\n", MAVMPC_FUZZ_TARGET);
      std::abort();
    }
    return *t;
  }();
  const std::string text(reinterpret_cast<const char*>(data), size);
  const mavmpc::fuzz::Outcome outcome = mavmpc::fuzz::run_one(target, text);
  if (!outcome.problem.empty()) {
    std::fprintf(stderr, "%s: loader broke its contract: %s\n", MAVMPC_FUZZ_TARGET,
                 outcome.problem.c_str());
    std::abort();
  }
  return 0;
}
