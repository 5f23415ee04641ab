// imuctl sim SCENARIO --pty PROTOCOL: the simulated IMU written to a pseudo-terminal in a device
// protocol, paced to real time, so `imud --device serial:PTY` (or any serial tool) reads it as it
// would a device on a USB cable.

#include "cmd_sim_pty.hpp"
#include "stop_signal.hpp"

#include "imud/drivers/pseudo_terminal.hpp"
#include "imud/drivers/serial/serial_protocol.hpp"
#include "imud/drivers/sim_source.hpp"
#include "imud/sim/builtin_scenarios.hpp"

#include <cstdio>
#include <vector>

int imud::imuctl::run_sim_pty(const SimPtyOptions& o) {
  const imud::drivers::SimEncoding* encoding = imud::drivers::find_sim_encoding(o.protocol);
  if (!encoding) {
    std::fprintf(stderr, "imuctl sim: --pty %s: expected one of %s\n", o.protocol.c_str(),
                 imud::drivers::sim_encoding_names().c_str());
    return 2;
  }
  imud::sim::Scenario scenario = imud::sim::load_scenario(o.scenario);
  imud::drivers::SimSourceOptions sim_options;
  sim_options.rate_hz = o.rate_hz;
  sim_options.seed = o.seed;
  sim_options.ideal = o.ideal;
  sim_options.duration_s = o.duration_s;
  imud::drivers::SimSource source("sim:" + o.scenario, std::move(scenario), sim_options);

  imud::drivers::PseudoTerminal pty;
  if (!o.link_path.empty()) pty.create_link(o.link_path);
  std::printf("%s\n", o.link_path.empty() ? pty.slave_path().c_str() : o.link_path.c_str());
  std::fflush(stdout);

  const imud::drivers::SimEncoder encode = encoding->make();
  imuctl::install_stop_signals();
  std::vector<std::uint8_t> bytes;
  while (!imuctl::stop_requested()) {
    imud::fusion::ImuSample sample;
    const auto status = source.read(sample, std::chrono::milliseconds(100));
    if (status == imud::drivers::ReadStatus::end) break;
    if (status != imud::drivers::ReadStatus::sample) continue;
    bytes.clear();
    encode(sample, bytes);
    pty.write(bytes);  // like a device: bytes nobody reads are lost, the clock goes on
  }
  if (pty.dropped_bytes() > 0)
    std::fprintf(stderr, "imuctl sim: %llu bytes dropped while nobody read the pty\n",
                 static_cast<unsigned long long>(pty.dropped_bytes()));
  return 0;
}
