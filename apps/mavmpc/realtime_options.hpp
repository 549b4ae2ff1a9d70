#pragma once
// The real-time flags of `mavmpc fly` and `mavmpc sim` (--lock-memory, --realtime-priority,
// --cpu) onto core/realtime.hpp.
#include <CLI/CLI.hpp>

#include "mavmpc/core/realtime.hpp"

namespace mavmpc::cli {

void add_realtime_options(CLI::App* command, RealtimeSettings* settings);
/// Applies them (a ConfigError, exit 2, when the system refuses) and says what was applied.
void apply_realtime_options(const RealtimeSettings& settings, bool quiet);

}  // namespace mavmpc::cli
