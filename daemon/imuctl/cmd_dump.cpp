// imuctl dump [HOST:PORT]: the daemon's JSON stream on stdout, one object per line, for scripts.

#include "commands.hpp"
#include "option_range.hpp"
#include "stop_signal.hpp"

#include "listen_address.hpp"
#include "tcp_client.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <memory>

namespace imud::imuctl {

namespace {


struct DumpOptions {
  std::string address = "127.0.0.1:2948";
  double rate_hz = 0;
  bool imu = false;
  bool timing = false;
  std::string frame = "ENU";
  std::string device;
  long count = 0;
};

int run_dump(const DumpOptions& o) {
  const auto address = daemon::parse_listen_address(o.address);
  if (!address) {
    spdlog::error("'{}' is not HOST:PORT", o.address);
    return 2;
  }
  install_stop_signals();
  daemon::TcpLineClient client;
  try {
    client.connect(address->host, address->port, std::chrono::seconds(5));
    nlohmann::ordered_json watch{{"enable", true}, {"json", true}, {"frame", o.frame}};
    if (o.rate_hz > 0) watch["rate"] = o.rate_hz;
    if (o.imu) watch["imu"] = true;
    if (o.timing) watch["timing"] = true;
    if (!o.device.empty()) watch["device"] = o.device;
    client.send("?WATCH=" + watch.dump() + ";\n");
    long objects = 0;
    while (!stop_requested()) {
      const auto line = client.read_line(std::chrono::milliseconds(200));
      if (!line) continue;
      std::fputs(line->c_str(), stdout);
      std::fputc('\n', stdout);
      if (std::fflush(stdout) != 0) return 0;  // the reader went away (e.g. `| head`)
      if (o.count > 0 && ++objects >= o.count) break;
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

void add_dump_command(CLI::App& app) {
  auto options = std::make_shared<DumpOptions>();
  auto* cmd = app.add_subcommand("dump", "Print the daemon's JSON stream, one object per line");
  cmd->add_option("address", options->address, "imud's HOST:PORT")->capture_default_str();
  cmd->add_option("--rate", options->rate_hz, "at most this many reports per second per device (0: all)")
      ->check(imud::imuctl::in_range(imud::daemon::ranges::kMessageRate_Hz));
  cmd->add_flag("--imu", options->imu, "also the raw measurements (class IMU)");
  cmd->add_flag("--timing", options->timing, "add imud_t_in_ns (for latency measurements)");
  cmd->add_option("--frame", options->frame, "world frame of the angles")->check(CLI::IsMember({"ENU", "NED"}));
  cmd->add_option("--device", options->device, "only this device");
  cmd->add_option("-n,--count", options->count, "stop after this many objects (0: never)");
  cmd->callback([options] { exit_code() = run_dump(*options); });
}

}  // namespace imud::imuctl
