#pragma once
#include <CLI/CLI.hpp>

namespace mavmpc::cli {

/// `mavmpc run --scenario FILE --controller NAME --out DIR`.
void add_run_command(CLI::App& app);
/// `mavmpc sysid`: identify tau and k of the attitude loop (docs/sysid.md).
void add_sysid_command(CLI::App& app);
/// `mavmpc bench --controller NAME`: solve-time statistics of a controller's update.
void add_bench_command(CLI::App& app);
/// `mavmpc compare --out DIR`: the paper's experiment suite, report and plots.
void add_compare_command(CLI::App& app);

/// `mavmpc fly`: fly a MAVLink vehicle (docs/mavlink.md).
void add_fly_command(CLI::App& app);
/// `mavmpc sim`: the simulator as a MAVLink vehicle.
void add_sim_command(CLI::App& app);

/// Exit code set by the command that ran (0 success, 1 a run crashed or failed, 2 bad input,
/// 3 a run could not follow its reference, 128 + signal a run stopped by a signal).
int exit_code();
void set_exit_code(int code);

}  // namespace mavmpc::cli
