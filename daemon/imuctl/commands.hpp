#pragma once
// imuctl's subcommands, one file each; main.cpp only wires them into CLI11.

namespace CLI {
class App;
}

namespace imud::imuctl {

/// Each adds its subcommand to `app`; the subcommand's callback runs it and sets the exit code
/// through exit_code().
void add_sim_command(CLI::App& app);
void add_fuse_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_watch_command(CLI::App& app);
void add_dump_command(CLI::App& app);
void add_hid_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);
void add_allan_command(CLI::App& app);

/// The process exit code a subcommand asked for (0 by default).
int& exit_code();

}  // namespace imud::imuctl
