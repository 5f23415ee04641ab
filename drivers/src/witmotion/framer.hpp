#pragma once
// WitMotion framer: standard 11-byte frames 0x55, TYPE (0x50…0x5F), 8 data bytes, SUM (low byte of
// the sum of bytes 0…9), and the Bluetooth family's 20-byte packets 0x55 0x61 / 0x55 0x71 (no
// checksum). Resynchronises by sliding to the next 0x55; on a bad sum it drops one byte and tries
// again.
//
// Locking: an 8-bit sum passes on one random frame in 4096 (type nibble and sum), so on noise at
// MB/s a few "frames" a second would pass, and a packet without checksum passes on any 0x55 0x61.
// A device sends its frames back to back, so after a resync a frame is returned only when
// kFramesToLock frames of its family follow one another without a byte between them; from then on
// (locked) each frame needs only its own check, until one fails. Random bytes then pass about once
// in 2^60 bytes. The price: the first frames after a resync wait for the two after them.

#include "imud/drivers/framer.hpp"

namespace imud::drivers::witmotion {

class WitmotionFramer final : public Framer {
 public:
  void feed(std::span<const std::uint8_t> bytes) override { queue_.append(bytes); }
  std::optional<std::span<const std::uint8_t>> next_frame() override;
  static constexpr std::size_t kFramesToLock = 3;

  void reset() override {
    queue_.clear();
    locked_ = false;
  }
  bool locked() const { return locked_; }
  /// Frames that passed their own check but were not followed by others (noise, mostly).
  std::uint64_t unconfirmed() const { return unconfirmed_; }

 private:
  ByteQueue queue_;
  bool locked_ = false;
  std::uint64_t unconfirmed_ = 0;
};

}  // namespace imud::drivers::witmotion
