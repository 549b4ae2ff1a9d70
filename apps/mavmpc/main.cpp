// mavmpc: the command line. Maps files and flags onto library types; all printing and file
// writing happens here, never in the library.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "mavmpc/core/config_error.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "mavmpc: model-predictive trajectory tracking for multirotors "
      "(Kamel, Burri & Siegwart, IFAC 2017, and beyond)"};
  app.require_subcommand(1);
  mavmpc::cli::add_run_command(app);
  mavmpc::cli::add_sysid_command(app);
  mavmpc::cli::add_bench_command(app);
  mavmpc::cli::add_compare_command(app);
  mavmpc::cli::add_fly_command(app);
  mavmpc::cli::add_sim_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const mavmpc::ConfigError& e) {
    std::fprintf(stderr, "mavmpc: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mavmpc: error: %s\n", e.what());
    return 1;
  }
  return mavmpc::cli::exit_code();
}
