#pragma once
/// \file Keeping a flight loop's deadline on a busy computer, as a companion computer's set-up
/// does: memory locked against paging (mlockall), a SCHED_FIFO priority above every ordinary
/// process, and a CPU of its own. Linux; applied to the calling process before it flies.

#include <optional>
#include <string>

namespace mavmpc {

struct RealtimeSettings {
  bool lock_memory = false;          ///< mlockall(MCL_CURRENT | MCL_FUTURE)
  std::optional<int> fifo_priority;  ///< SCHED_FIFO at this priority (1 lowest .. 99)
  std::optional<int> cpu;            ///< run only on this CPU (sched_setaffinity)
  /// ConfigError naming the flag (`--realtime-priority`, `--cpu`), its value and the range.
  void validate() const;
  bool any() const { return lock_memory || fifo_priority || cpu; }
};

/// Validates and applies the settings to the calling thread and the process (threads started
/// later inherit them), in the order CPU, memory, scheduler. Throws ConfigError on the first that
/// fails, with the system's reason and, when not permitted, the capability or limit that is
/// missing and its value now (memory: CAP_IPC_LOCK or RLIMIT_MEMLOCK; priority: CAP_SYS_NICE or
/// RLIMIT_RTPRIO; CPU: the CPUs this process may use). Returns what it applied, for a message.
std::string apply_realtime_settings(const RealtimeSettings& settings);

}  // namespace mavmpc
