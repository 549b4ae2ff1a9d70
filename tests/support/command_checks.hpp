#pragma once
// Shared assertion for closed-loop tests: every command sent was finite and inside the limits.
#include <gtest/gtest.h>

#include "mavmpc/experiment/closed_loop.hpp"
#include "mavmpc/model/command_limits.hpp"

namespace mavmpc::test {

inline void expect_commands_within_limits(const RunResult& r, const VehicleParams& v) {
  for (const TickRecord& t : r.ticks) {
    ASSERT_TRUE(within_limits(t.command, v.limits))
        << t.time_s << ": " << t.command.roll_rad << " " << t.command.pitch_rad << " "
        << t.command.yaw_rate_radps << " " << t.command.thrust_n;
  }
}

}  // namespace mavmpc::test
