// imuctl: the tool for people. Subcommands live in cmd_*.cpp.

#include "commands.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <exception>

int& imud::imuctl::exit_code() {
  static int code = 0;
  return code;
}

int main(int argc, char** argv) {
  CLI::App app{"imuctl: simulate, fuse, evaluate and watch IMU orientation"};
  app.require_subcommand(1);
  imud::imuctl::add_sim_command(app);
  imud::imuctl::add_fuse_command(app);
  imud::imuctl::add_eval_command(app);
  imud::imuctl::add_watch_command(app);
  imud::imuctl::add_dump_command(app);
  imud::imuctl::add_hid_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return imud::imuctl::exit_code();
}
