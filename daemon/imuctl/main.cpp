// imuctl: the tool for people. Subcommands live in cmd_*.cpp.

#include "build_info.hpp"
#include "commands.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <exception>
#include <string>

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
  imud::imuctl::add_calibrate_command(app);
  imud::imuctl::add_allan_command(app);
  app.set_version_flag("--version", imud::build_info::version_text("imuctl"), imud::build_info::kVersionFlagHelp);
  // The device URIs under the help of imuctl and of its HID commands, a pointer to them elsewhere.
  const std::string devices(imud::build_info::device_uris());
  app.footer(devices);
  for (CLI::App* cmd : app.get_subcommands({})) {
    cmd->footer(cmd->get_name() == "hid" ? devices : "Device URIs: imuctl --help, or README.md, section \"Devices\".");
    for (CLI::App* sub : cmd->get_subcommands({})) sub->footer(devices);
  }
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
