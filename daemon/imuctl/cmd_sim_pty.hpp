#pragma once
// imuctl sim SCENARIO --pty PROTOCOL [--link PATH]: the simulator as a serial device.

#include <cstdint>
#include <optional>
#include <string>

namespace imud::imuctl {

struct SimPtyOptions {
  std::string scenario;
  std::string protocol;  // a SimEncoding name (serial_protocol.hpp): witmotion, mavlink, ximu3, …
  std::string link_path;  // optional symlink to the pty slave
  std::optional<double> duration_s;
  std::optional<std::uint64_t> seed;
  std::optional<double> rate_hz;
  bool ideal = false;
};

/// Opens a pty, prints its slave path, writes the scenario's IMU samples to it in real time in the
/// protocol until SIGINT/SIGTERM (or the duration). Returns the exit code.
int run_sim_pty(const SimPtyOptions& options);

}  // namespace imud::imuctl
