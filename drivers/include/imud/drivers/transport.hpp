#pragma once
// The byte pipe under a serial driver: read with a timeout, write. Serial ports, ptys and test doubles
// implement it, so tests replace the hardware, not the logic.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>

namespace imud::drivers {

/// The transport failed for good (device unplugged, port closed); reopen to continue.
class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Transport {
 public:
  virtual ~Transport() = default;
  /// Waits at most `timeout` for bytes; returns how many were read (0: timeout). Throws
  /// TransportError when the port has failed.
  virtual std::size_t read(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) = 0;
  /// Writes everything or throws TransportError.
  virtual void write(std::span<const std::uint8_t> bytes) = 0;
};

}  // namespace imud::drivers
