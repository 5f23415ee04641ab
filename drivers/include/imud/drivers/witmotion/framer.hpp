#pragma once
// WitMotion standard protocol framer: 11-byte frames 0x55, TYPE (0x50…0x5F), 8 data bytes, SUM
// (low byte of the sum of bytes 0…9). Resynchronises by sliding to the next 0x55; on a bad sum it
// drops one byte and tries again (PROTOCOLS.md).

#include "imud/drivers/framer.hpp"

namespace imud::drivers::witmotion {

class WitmotionFramer final : public Framer {
 public:
  void feed(std::span<const std::uint8_t> bytes) override { queue_.append(bytes); }
  std::optional<std::span<const std::uint8_t>> next_frame() override;
  void reset() override { queue_.clear(); }

 private:
  ByteQueue queue_;
};

}  // namespace imud::drivers::witmotion
