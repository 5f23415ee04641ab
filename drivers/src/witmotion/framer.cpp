#include "imud/drivers/witmotion/framer.hpp"

#include "imud/drivers/witmotion/decoder.hpp"

namespace imud::drivers::witmotion {

std::optional<std::span<const std::uint8_t>> WitmotionFramer::next_frame() {
  while (queue_.size() > 0) {
    const auto bytes = queue_.view();
    if (bytes[0] != kStartByte) {
      queue_.consume(1);
      ++counters_.skipped_bytes;
      continue;
    }
    if (bytes.size() >= 2 && (bytes[1] < 0x50 || bytes[1] > 0x5F)) {  // not a standard frame type
      queue_.consume(1);
      ++counters_.skipped_bytes;
      continue;
    }
    if (bytes.size() < kFrameSize) return std::nullopt;
    const auto frame = bytes.first(kFrameSize);
    if (checksum(frame) != frame[kFrameSize - 1]) {
      // The 0x55 may have been data: drop one byte and look again from the next.
      queue_.consume(1);
      ++counters_.bad_checksums;
      continue;
    }
    queue_.consume(kFrameSize);
    ++counters_.frames;
    return frame;
  }
  return std::nullopt;
}

}  // namespace imud::drivers::witmotion
