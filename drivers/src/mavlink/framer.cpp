#include "imud/drivers/mavlink/framer.hpp"

#include "imud/drivers/byte_order.hpp"
#include "imud/drivers/mavlink/crc.hpp"
#include "imud/drivers/mavlink/decoder.hpp"

namespace imud::drivers::mavlink {

std::optional<std::span<const std::uint8_t>> MavlinkFramer::next_frame() {
  while (queue_.size() > 0) {
    const auto bytes = queue_.view();
    if (bytes[0] != kStartV2) {
      queue_.consume(1);
      ++counters_.skipped_bytes;
      continue;
    }
    if (bytes.size() < kHeaderSize) return std::nullopt;
    const std::uint8_t len = bytes[1];
    const std::uint8_t incompat = bytes[2];
    const std::uint32_t msgid = bytes[7] | (bytes[8] << 8) | (static_cast<std::uint32_t>(bytes[9]) << 16);
    const auto extra = crc_extra(msgid);
    if ((incompat & ~kIncompatSigned) != 0 || !extra) {
      // Unsupported flags must be dropped (mavlink.io); unknown ids cannot be checked.
      if (!extra) ++unknown_ids_;
      queue_.consume(1);
      ++counters_.skipped_bytes;
      continue;
    }
    const std::size_t total = frame_length(len, incompat);
    if (bytes.size() < total) return std::nullopt;
    std::uint16_t crc = crc16_mcrf4xx(bytes.subspan(1, kHeaderSize - 1 + len));
    crc = crc_accumulate(*extra, crc);
    if (crc != read_u16_le(bytes, kHeaderSize + len)) {
      queue_.consume(1);
      ++counters_.bad_checksums;
      continue;
    }
    const auto frame = bytes.first(total);
    queue_.consume(total);
    ++counters_.frames;
    return frame;
  }
  return std::nullopt;
}

}  // namespace imud::drivers::mavlink
