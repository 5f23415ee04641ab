// Placeholder until the 'fuse' subcommand is written.
#include "commands.hpp"

#include <CLI/CLI.hpp>

void imud::imuctl::add_fuse_command(CLI::App& app) {
  app.add_subcommand("fuse", "(not built yet)")->callback([] { exit_code() = 2; });
}
