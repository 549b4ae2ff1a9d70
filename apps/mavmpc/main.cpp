// mavmpc: the command line. Maps files and flags onto library types; all printing and file
// writing happens here, never in the library.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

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
  // An unknown word where the command goes: say which commands exist (CLI11 would only say "A
  // subcommand is required").
  const std::vector<const CLI::App*> commands =
      static_cast<const CLI::App&>(app).get_subcommands([](const CLI::App*) { return true; });
  bool known = false;
  std::string names;
  for (const CLI::App* sub : commands) {
    known = known || (argc >= 2 && sub->check_name(argv[1]));
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  if (argc >= 2 && argv[1][0] != '-' && !known) {
    std::fprintf(stderr,
                 "mavmpc: error: unknown command '%s'; the commands are: %s (see mavmpc "
                 "--help)\n",
                 argv[1], names.c_str());
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the message; its own exit codes (105, 106, ...) become the documented 2 for
    // bad input, and --help stays 0.
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const mavmpc::ConfigError& e) {
    std::fprintf(stderr, "mavmpc: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mavmpc: error: %s\n", e.what());
    return 1;
  }
  return mavmpc::cli::exit_code();
}
