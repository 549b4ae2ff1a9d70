#pragma once
// Where the command line finds the files it ships (config/scenarios, config/faults,
// scripts/plot_compare.py) when a default path is used and the working directory is not the
// repository root.

#include <string>

namespace mavmpc::cli {

/// The default relative path `relative` (e.g. "config/scenarios/step_x.yaml") resolved in this
/// order: the working directory; $MAVMPC_DATA_DIR; the installed data directory next to the
/// program (<prefix>/share/mavmpc, see README "Install"); the source tree the program was built
/// from. Throws ConfigError listing where it looked and how to point at the files if none holds
/// it.
std::string find_shipped_file(const std::string& relative);

}  // namespace mavmpc::cli
