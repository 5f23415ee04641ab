#pragma once
// A pseudo-terminal whose slave side looks like a serial port: the simulator writes a device's bytes
// to the master, a driver opens the slave path. Raw mode is set from the master, so nothing echoes
// or translates bytes (CR → LF) whoever opens the slave.

#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace imud::drivers {

class PseudoTerminal {
 public:
  /// posix_openpt, grantpt, unlockpt; throws std::runtime_error on failure.
  PseudoTerminal();
  ~PseudoTerminal();
  PseudoTerminal(const PseudoTerminal&) = delete;
  PseudoTerminal& operator=(const PseudoTerminal&) = delete;

  const std::string& slave_path() const { return slave_path_; }
  int master_fd() const { return master_fd_; }

  /// Writes without blocking; returns false when the bytes were dropped because the slave side's
  /// buffer is full (nobody reading) — a device keeps sending whether anyone listens or not.
  bool write(std::span<const std::uint8_t> bytes);
  std::uint64_t dropped_bytes() const { return dropped_bytes_; }

  /// Points `link_path` at the slave (replacing an existing symlink, never a regular file); it is
  /// removed again on destruction if it still points here. Throws std::runtime_error.
  void create_link(const std::string& link_path);

 private:
  int master_fd_ = -1;
  std::string slave_path_;
  std::optional<std::string> link_path_;
  std::uint64_t dropped_bytes_ = 0;
};

}  // namespace imud::drivers
