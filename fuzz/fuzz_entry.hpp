#pragma once
/// \file One entry point per file loader, shared by the libFuzzer targets (fuzz/fuzz_main.cpp)
/// and the corpus regression test (tests/fuzz_regression/), so both judge an input the same way.
///
/// The contract every loader must keep, whatever bytes it is given: it returns a usable object
/// or throws mavmpc::ConfigError whose message is not empty and names the source. Any other
/// exception is a bug (the entry reports it as a problem); a crash, a hang or a sanitizer report
/// is a bug the harness (libFuzzer, ASan, UBSan, the test's timeout) reports.

#include <optional>
#include <string>
#include <vector>

namespace mavmpc::fuzz {

enum class Target {
  kVehicleYaml,    ///< parse_vehicle_yaml
  kScenarioYaml,   ///< parse_scenario_yaml (relative paths resolve in config/scenarios/)
  kTrajectoryCsv,  ///< CsvTrajectory::from_text
  kSysidLog,       ///< parse_attitude_log_csv
  /// mavlink::FrameParser on a byte stream: never throws; every frame it returns is of a known
  /// message, re-encodes to a frame that parses back to itself, decodes, and the same frames
  /// come out when the stream is split into chunks.
  kMavlinkStream,
  /// DataflashLog (every numeric and text column of every record read), then
  /// parse_dataflash_attitude_log.
  kDataflashLog,
  /// UlogLog (every basic field of every data message read), then parse_ulog_attitude_log.
  kUlogLog,
};

/// Every target, in a fixed order.
const std::vector<Target>& all_targets();
/// "vehicle_yaml", "scenario_yaml", "trajectory_csv", "sysid_log", "mavlink_stream",
/// "dataflash_log", "ulog_log": the fuzzer's and the corpus folder's name.
const char* target_name(Target target);
std::optional<Target> target_from_name(const std::string& name);
/// The source name the entry passes to the loader ("fuzz_input.yaml", "fuzz_input.csv",
/// "fuzz_input.BIN", ...); a ConfigError message must contain it.
const char* source_name(Target target);

struct Outcome {
  bool loaded = false;  ///< the loader returned an object (and it passed the checks below)
  std::string error;    ///< the ConfigError message when it threw one
  /// Empty when the loader kept its contract; otherwise what went wrong (a bug): an exception
  /// other than ConfigError, a ConfigError with an empty message or one not naming the source,
  /// or a loaded object that is unusable (e.g. a trajectory that samples to NaN).
  std::string problem;
};

/// Feeds text to the target's loader and checks the result. Never throws.
Outcome run_one(Target target, const std::string& text);

}  // namespace mavmpc::fuzz
