#pragma once
#include <CLI/CLI.hpp>

namespace mavmpc::cli {

/// `mavmpc run --scenario FILE --controller NAME --out DIR`.
void add_run_command(CLI::App& app);
void add_sysid_command(CLI::App& app);

/// Exit code set by the command that ran (0 success, 1 a run crashed, 2 bad input).
int exit_code();
void set_exit_code(int code);

}  // namespace mavmpc::cli
