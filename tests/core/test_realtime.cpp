// The real-time settings: ranges, CPU affinity applied and restored, and the refusals a user
// meets without the privilege (in a child process that gave it up, so the test process keeps
// its own scheduling and memory).
#include <gtest/gtest.h>
#include <linux/capability.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/core/realtime.hpp"

namespace mavmpc {
namespace {

std::string error_of(const RealtimeSettings& s) {
  try {
    apply_realtime_settings(s);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Realtime, RefusesValuesOutsideTheirRangesNamingTheFlag) {
  RealtimeSettings s;
  s.fifo_priority = 0;
  EXPECT_NE(error_of(s).find("'--realtime-priority' = 0: must be in [1, 99]"), std::string::npos)
      << error_of(s);
  s.fifo_priority = 100;
  EXPECT_NE(error_of(s).find("'--realtime-priority' = 100"), std::string::npos);
  s = RealtimeSettings{};
  s.cpu = -1;
  EXPECT_NE(error_of(s).find("'--cpu' = -1"), std::string::npos) << error_of(s);
  s.cpu = CPU_SETSIZE;
  EXPECT_NE(error_of(s).find("'--cpu'"), std::string::npos);
  EXPECT_FALSE(RealtimeSettings{}.any());
  EXPECT_EQ(apply_realtime_settings(RealtimeSettings{}), "");
}

TEST(Realtime, PinsTheProcessToTheCpuAndRefusesOneItMayNotUse) {
  cpu_set_t before;
  ASSERT_EQ(sched_getaffinity(0, sizeof(before), &before), 0);
  int last_allowed = -1;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(c, &before)) last_allowed = c;
  }
  ASSERT_GE(last_allowed, 0);
  RealtimeSettings s;
  s.cpu = last_allowed;
  EXPECT_EQ(apply_realtime_settings(s), "on CPU " + std::to_string(last_allowed));
  cpu_set_t now;
  ASSERT_EQ(sched_getaffinity(0, sizeof(now), &now), 0);
  EXPECT_EQ(CPU_COUNT(&now), 1);
  EXPECT_TRUE(CPU_ISSET(last_allowed, &now));
  ASSERT_EQ(sched_setaffinity(0, sizeof(before), &before), 0);
  // A CPU outside the allowed set names the ones there are.
  int missing = 0;
  while (missing < CPU_SETSIZE && CPU_ISSET(missing, &before)) ++missing;
  if (missing < CPU_SETSIZE) {
    s.cpu = missing;
    const std::string e = error_of(s);
    EXPECT_NE(e.find("--cpu " + std::to_string(missing) + ": not a CPU this process may run on"),
              std::string::npos)
        << e;
  }
}

/// Runs apply_realtime_settings in a child without the capability and with the limit at 0;
/// returns the child's error text ("" if it was applied).
std::string refusal_without(int capability, int resource, const RealtimeSettings& s) {
  int fds[2];
  if (pipe(fds) != 0) return "pipe failed";
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
    __user_cap_data_struct data[2] = {};
    std::string text = "the child could not give up the privilege";
    const auto bit = 1u << (capability % 32);
    bool dropped = syscall(SYS_capget, &header, data) == 0;
    data[capability / 32].effective &= ~bit;
    data[capability / 32].permitted &= ~bit;
    dropped = dropped && syscall(SYS_capset, &header, data) == 0;
    const rlimit zero{0, 0};
    dropped = dropped && setrlimit(resource, &zero) == 0;
    // Only without the privilege: with it, mlockall would lock the whole (sanitizer-sized) process.
    if (dropped) {
      try {
        apply_realtime_settings(s);
        text = "";
      } catch (const ConfigError& e) {
        text = e.what();
      }
    }
    if (write(fds[1], text.data(), text.size()) < 0) _exit(2);
    _exit(0);
  }
  close(fds[1]);
  std::string out;
  char buffer[512];
  for (ssize_t n; (n = read(fds[0], buffer, sizeof(buffer))) > 0;) out.append(buffer, n);
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return out;
}

TEST(Realtime, WithoutThePrivilegeSchedFifoNamesTheCapabilityAndLimit) {
  RealtimeSettings fifo;
  fifo.fifo_priority = 10;
  const std::string e = refusal_without(CAP_SYS_NICE, RLIMIT_RTPRIO, fifo);
  EXPECT_NE(e.find("--realtime-priority 10: sched_setscheduler(SCHED_FIFO) failed"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("CAP_SYS_NICE"), std::string::npos) << e;
  EXPECT_NE(e.find("RLIMIT_RTPRIO"), std::string::npos) << e;
  EXPECT_NE(e.find("ulimit -r, now 0"), std::string::npos) << e;
}

// AddressSanitizer replaces mlockall() by a no-op that succeeds (locking its shadow memory would
// take the machine's RAM), so there is nothing to refuse in such a build.
#if defined(__SANITIZE_ADDRESS__)
#define MAVMPC_MLOCKALL_INTERCEPTED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MAVMPC_MLOCKALL_INTERCEPTED 1
#endif
#endif

TEST(Realtime, WithoutThePrivilegeLockingMemoryNamesTheCapabilityAndLimit) {
#ifdef MAVMPC_MLOCKALL_INTERCEPTED
  GTEST_SKIP() << "AddressSanitizer makes mlockall() a no-op";
#endif
  RealtimeSettings memory;
  memory.lock_memory = true;
  const std::string m = refusal_without(CAP_IPC_LOCK, RLIMIT_MEMLOCK, memory);
  EXPECT_NE(m.find("--lock-memory: mlockall(MCL_CURRENT | MCL_FUTURE) failed"), std::string::npos)
      << m;
  EXPECT_NE(m.find("CAP_IPC_LOCK"), std::string::npos) << m;
  EXPECT_NE(m.find("RLIMIT_MEMLOCK"), std::string::npos) << m;
  EXPECT_NE(m.find("ulimit -l, now 0 kB"), std::string::npos) << m;
}

}  // namespace
}  // namespace mavmpc
