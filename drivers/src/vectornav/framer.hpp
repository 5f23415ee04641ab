#pragma once
// VectorNav ASCII framer: lines from '$' to LF (CR dropped), at most kMaxLine bytes, returned only
// when their checksum (8-bit XOR or CRC-16, vectornav/decoder.hpp) matches; bytes outside a line
// are skipped (the binary protocol's 0xFA packets, if both are on, among them).

#include "serial/queued_framer.hpp"

namespace imud::drivers::vectornav {

class VectornavFramer final : public QueuedFramer {
 public:
  std::optional<std::span<const std::uint8_t>> next_frame() override;
};

}  // namespace imud::drivers::vectornav
