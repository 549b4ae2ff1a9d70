#pragma once
// Shared assertion for closed-loop tests: every command sent was finite and inside the limits.
#include <gtest/gtest.h>

#include <cmath>

#include "mavmpc/experiment/closed_loop.hpp"

namespace mavmpc::test {

inline void expect_commands_within_limits(const RunResult& r, const VehicleParams& v) {
  for (const TickRecord& t : r.ticks) {
    ASSERT_TRUE(is_finite(t.command)) << t.time_s;
    ASSERT_LE(std::abs(t.command.roll_rad), v.limits.roll_max_rad + 1e-12) << t.time_s;
    ASSERT_LE(std::abs(t.command.pitch_rad), v.limits.pitch_max_rad + 1e-12) << t.time_s;
    ASSERT_LE(std::abs(t.command.yaw_rate_radps), v.limits.yaw_rate_max_radps + 1e-12);
    ASSERT_GE(t.command.thrust_n, v.limits.thrust_min_n - 1e-12) << t.time_s;
    ASSERT_LE(t.command.thrust_n, v.limits.thrust_max_n + 1e-12) << t.time_s;
  }
}

}  // namespace mavmpc::test
