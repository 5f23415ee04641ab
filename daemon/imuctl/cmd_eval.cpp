// Placeholder until the 'eval' subcommand is written.
#include "commands.hpp"

#include <CLI/CLI.hpp>

void imud::imuctl::add_eval_command(CLI::App& app) {
  app.add_subcommand("eval", "(not built yet)")->callback([] { exit_code() = 2; });
}
