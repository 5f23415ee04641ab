#include "bno08x_rvc/framer.hpp"

#include "bno08x_rvc/decoder.hpp"

namespace imud::drivers::bno08x_rvc {

std::optional<std::span<const std::uint8_t>> RvcFramer::next_frame() {
  while (queue_.size() >= 2) {
    const auto v = queue_.view();
    if (v[0] != kHeaderByte || v[1] != kHeaderByte) {
      queue_.consume(1);
      ++counters_.skipped_bytes;
      continue;
    }
    if (v.size() < kFrameSize) return std::nullopt;
    const auto frame = v.first(kFrameSize);
    if (checksum(frame) != frame[kFrameSize - 1]) {
      queue_.consume(1);
      ++counters_.bad_checksums;
      continue;
    }
    queue_.consume(kFrameSize);  // the span stays valid: consume only moves the head
    ++counters_.frames;
    return frame;
  }
  return std::nullopt;
}

}  // namespace imud::drivers::bno08x_rvc
