#pragma once
// x-IMU3 framer: every message ends in LF (0x0A). A message whose first byte is ≥ 0x80 is binary and
// byte-stuffed (0xDB 0xDC → 0x0A, 0xDB 0xDD → 0xDB): the framer returns it unstuffed, without the LF.
// ASCII lines come back as they are, without the LF (a trailing CR is the decoder's business). The
// protocol has no checksum: a bad line is found by the decoder. A binary message with a bad escape
// (0xDB followed by anything else) counts as a bad checksum; lines longer than kMaxMessage are
// dropped (a stream that is not x-IMU3 at all).

#include "imud/drivers/framer.hpp"

namespace imud::drivers::ximu3 {

inline constexpr std::size_t kMaxMessage = 1024;

class Ximu3Framer final : public Framer {
 public:
  void feed(std::span<const std::uint8_t> bytes) override { queue_.append(bytes); }
  std::optional<std::span<const std::uint8_t>> next_frame() override;
  void reset() override {
    queue_.clear();
    scanned_ = 0;
  }

 private:
  ByteQueue queue_;
  std::size_t scanned_ = 0;  // bytes of the queue already known to hold no LF
  std::vector<std::uint8_t> message_;
};

}  // namespace imud::drivers::ximu3
