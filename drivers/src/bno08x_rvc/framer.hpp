#pragma once
// BNO08x UART-RVC framer: 19-byte frames starting 0xAA 0xAA, checked by their 8-bit sum
// (bno08x_rvc/decoder.hpp). Slides to the next 0xAA 0xAA; on a bad sum drops one byte and tries
// again (the index or an angle may hold 0xAA bytes).

#include "serial/queued_framer.hpp"

namespace imud::drivers::bno08x_rvc {

class RvcFramer final : public QueuedFramer {
 public:
  std::optional<std::span<const std::uint8_t>> next_frame() override;
};

}  // namespace imud::drivers::bno08x_rvc
