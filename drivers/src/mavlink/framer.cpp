#include "mavlink/framer.hpp"

#include "imud/drivers/byte_order.hpp"
#include "mavlink/crc.hpp"
#include "mavlink/decoder.hpp"

namespace imud::drivers::mavlink {

std::optional<std::span<const std::uint8_t>> MavlinkFramer::next_frame() {
  while (queue_.size() > 0) {
    const auto bytes = queue_.view();
    if (bytes[0] != kStartV2 && bytes[0] != kStartV1) {
      queue_.consume(1);
      ++counters_.skipped_bytes;
      continue;
    }
    const bool v2 = bytes[0] == kStartV2;
    if (bytes.size() < (v2 ? kHeaderSize : kHeaderSizeV1)) return std::nullopt;
    const auto header = read_header(bytes);
    const std::uint8_t incompat = v2 ? bytes[2] : 0;
    const auto extra = crc_extra(header->msgid);
    if ((incompat & ~kIncompatSigned) != 0 || !extra) {
      // Unsupported flags must be dropped (mavlink.io); unknown ids cannot be checked.
      if (!extra) ++unknown_ids_;
      queue_.consume(1);
      ++counters_.skipped_bytes;
      continue;
    }
    // A v1 message has one length (v1 neither cuts payloads nor has extensions): a start whose
    // length byte differs is not a frame, whatever its CRC (random bytes pass a CRC-16 now and then,
    // and a false start with a long length would hold up the frames behind it).
    if (const auto v1_len = v1_payload_length(header->msgid); !v2 && v1_len && header->len != *v1_len) {
      queue_.consume(1);
      ++counters_.skipped_bytes;
      continue;
    }
    const std::size_t total = v2 ? frame_length(header->len, incompat) : frame_length_v1(header->len);
    if (bytes.size() < total) return std::nullopt;
    const std::size_t end = header->payload_offset + header->len;
    const std::uint16_t crc = crc_accumulate(*extra, crc16_mcrf4xx(bytes.subspan(1, end - 1)));
    if (crc != read_u16_le(bytes, end)) {
      queue_.consume(1);
      ++counters_.bad_checksums;
      continue;
    }
    const auto frame = bytes.first(total);
    queue_.consume(total);
    ++counters_.frames;
    if (v2)
      ++v2_frames_;
    else
      ++v1_frames_;
    return frame;
  }
  return std::nullopt;
}

}  // namespace imud::drivers::mavlink
