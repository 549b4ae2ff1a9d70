#include "mavmpc/core/realtime.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "mavmpc/core/config_error.hpp"

namespace mavmpc {
namespace {

constexpr const char* kWhere = "real-time settings";

std::string limit_text(int resource, const char* unit_word, double unit) {
  rlimit r{};
  if (getrlimit(resource, &r) != 0) return "unknown";
  if (r.rlim_cur == RLIM_INFINITY) return "unlimited";
  return std::to_string(static_cast<unsigned long long>(static_cast<double>(r.rlim_cur) / unit)) +
         unit_word;
}

// "0-1,4" for the CPUs in the set.
std::string cpu_list(const cpu_set_t& set) {
  std::string out;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (!CPU_ISSET(c, &set)) continue;
    int last = c;
    while (last + 1 < CPU_SETSIZE && CPU_ISSET(last + 1, &set)) ++last;
    out +=
        (out.empty() ? "" : ",") + std::to_string(c) + (last > c ? "-" + std::to_string(last) : "");
    c = last;
  }
  return out.empty() ? "none" : out;
}

void pin_to_cpu(int cpu) {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof(allowed), &allowed) != 0) {
    throw ConfigError(std::string("--cpu ") + std::to_string(cpu) +
                      ": cannot read this process's CPUs: " + std::strerror(errno));
  }
  if (!CPU_ISSET(cpu, &allowed)) {
    throw ConfigError("--cpu " + std::to_string(cpu) + ": not a CPU this process may run on (" +
                      cpu_list(allowed) + ")");
  }
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(cpu, &one);
  if (sched_setaffinity(0, sizeof(one), &one) != 0) {
    throw ConfigError("--cpu " + std::to_string(cpu) +
                      ": sched_setaffinity failed: " + std::strerror(errno));
  }
}

void lock_memory() {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return;
  const int e = errno;
  std::string text =
      std::string("--lock-memory: mlockall(MCL_CURRENT | MCL_FUTURE) failed: ") + std::strerror(e);
  if (e == EPERM || e == ENOMEM) {
    text +=
        "; locking all memory needs CAP_IPC_LOCK or an RLIMIT_MEMLOCK larger than the "
        "process (ulimit -l, now " +
        limit_text(RLIMIT_MEMLOCK, " kB", 1024.0) +
        "): run as root, grant the capability (setcap cap_ipc_lock+ep), or raise memlock "
        "in /etc/security/limits.conf";
  }
  throw ConfigError(text);
}

void set_fifo_priority(int priority) {
  sched_param p{};
  p.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &p) == 0) return;
  const int e = errno;
  std::string text = "--realtime-priority " + std::to_string(priority) +
                     ": sched_setscheduler(SCHED_FIFO) failed: " + std::strerror(e);
  if (e == EPERM) {
    text +=
        "; SCHED_FIFO needs CAP_SYS_NICE or an RLIMIT_RTPRIO of at least the priority "
        "(ulimit -r, now " +
        limit_text(RLIMIT_RTPRIO, "", 1.0) +
        "): run as root, grant the capability (setcap cap_sys_nice+ep), or raise rtprio in "
        "/etc/security/limits.conf; in a container the runtime must allow it too (e.g. "
        "--cap-add SYS_NICE)";
  }
  throw ConfigError(text);
}

}  // namespace

void RealtimeSettings::validate() const {
  if (fifo_priority)
    require_in_range(kWhere, "--realtime-priority", *fifo_priority, Range::closed(1, 99));
  if (cpu) require_in_range(kWhere, "--cpu", *cpu, Range::closed(0, CPU_SETSIZE - 1));
}

std::string apply_realtime_settings(const RealtimeSettings& settings) {
  settings.validate();
  std::string applied;
  const auto add = [&applied](const std::string& what) {
    applied += (applied.empty() ? "" : ", ") + what;
  };
  if (settings.cpu) {
    pin_to_cpu(*settings.cpu);
    add("on CPU " + std::to_string(*settings.cpu));
  }
  if (settings.lock_memory) {
    lock_memory();
    add("memory locked");
  }
  if (settings.fifo_priority) {
    set_fifo_priority(*settings.fifo_priority);
    add("SCHED_FIFO priority " + std::to_string(*settings.fifo_priority));
  }
  return applied;
}

}  // namespace mavmpc
