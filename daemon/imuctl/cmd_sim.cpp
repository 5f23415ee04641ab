// Placeholder until the 'sim' subcommand is written.
#include "commands.hpp"

#include <CLI/CLI.hpp>

void imud::imuctl::add_sim_command(CLI::App& app) {
  app.add_subcommand("sim", "(not built yet)")->callback([] { exit_code() = 2; });
}
