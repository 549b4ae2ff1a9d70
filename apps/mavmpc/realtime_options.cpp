#include "realtime_options.hpp"

#include <cstdio>
#include <string>

namespace mavmpc::cli {

void add_realtime_options(CLI::App* command, RealtimeSettings* settings) {
  command->add_flag("--lock-memory", settings->lock_memory,
                    "Lock all memory against paging (mlockall; needs CAP_IPC_LOCK or a large "
                    "enough RLIMIT_MEMLOCK)");
  command->add_option("--realtime-priority", settings->fifo_priority,
                      "Run under SCHED_FIFO at this priority, 1..99 (needs CAP_SYS_NICE or "
                      "RLIMIT_RTPRIO)");
  command->add_option("--cpu", settings->cpu, "Run only on this CPU (affinity)");
}

void apply_realtime_options(const RealtimeSettings& settings, bool quiet) {
  if (!settings.any()) return;
  const std::string applied = apply_realtime_settings(settings);
  if (!quiet) std::printf("real time: %s\n", applied.c_str());
}

}  // namespace mavmpc::cli
