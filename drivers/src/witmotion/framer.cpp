#include "witmotion/framer.hpp"

#include "witmotion/decoder.hpp"

namespace imud::drivers::witmotion {

namespace {

/// Size of a frame that passes its own checks at the start of `bytes`: 0 when there is none, or
/// nullopt when more bytes are needed to tell.
std::optional<std::size_t> frame_at(std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) return std::nullopt;
  if (bytes[0] != kStartByte) return 0;
  if (bytes.size() < 2) return std::nullopt;
  const std::size_t size = frame_size(bytes[1]);
  if (size == 0) return 0;
  if (bytes.size() < size) return std::nullopt;
  if (size == kFrameSize && checksum(bytes) != bytes[kFrameSize - 1]) return 0;
  return size;
}

}  // namespace

std::optional<std::span<const std::uint8_t>> WitmotionFramer::next_frame() {
  while (queue_.size() > 0) {
    const auto bytes = queue_.view();
    const auto size = frame_at(bytes);
    if (!size) return std::nullopt;
    if (*size == 0) {
      // The 0x55 may have been data: drop one byte and look again from the next.
      if (bytes[0] == kStartByte && bytes.size() >= 2 && frame_size(bytes[1]) == kFrameSize)
        ++counters_.bad_checksums;
      else
        ++counters_.skipped_bytes;
      locked_ = false;
      queue_.consume(1);
      continue;
    }
    if (!locked_) {
      // An 8-bit sum (or, for the Bluetooth family, none at all) passes on noise now and then: a
      // frame counts only when the frames after it follow back to back, as a device sends them.
      std::size_t at = *size;
      for (std::size_t n = 1; n < kFramesToLock; ++n) {
        const auto next = frame_at(bytes.subspan(at));
        if (!next) return std::nullopt;
        if (*next != *size) {  // no chain here (a chain keeps to one family)
          queue_.consume(1);
          ++counters_.skipped_bytes;
          ++unconfirmed_;
          at = 0;
          break;
        }
        at += *next;
      }
      if (at == 0) continue;
      locked_ = true;
    }
    const auto frame = bytes.first(*size);
    queue_.consume(*size);
    ++counters_.frames;
    return frame;
  }
  return std::nullopt;
}

}  // namespace imud::drivers::witmotion
