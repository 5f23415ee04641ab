// MAVLink v2: the whole serial path on the input as a byte stream, and the pure decoder on the input
// as one frame; then both again with every frame's CRC made right, since random bytes almost never
// pass a CRC-16 and the payload decoding behind it would go untested.

#include "serial_stream.hpp"

#include "mavlink/crc.hpp"
#include "mavlink/decoder.hpp"

#include <vector>

namespace {

using namespace imud::drivers::mavlink;

/// Writes the right CRC into every v2 frame with a checkable id that starts at a 0xFD, scanning on
/// after each frame.
std::vector<std::uint8_t> with_good_crcs(std::span<const std::uint8_t> in) {
  std::vector<std::uint8_t> out(in.begin(), in.end());
  std::size_t i = 0;
  while (i + kHeaderSize <= out.size()) {
    if (out[i] != kStartV2) {
      ++i;
      continue;
    }
    const std::uint8_t len = out[i + 1];
    const std::uint32_t msgid = out[i + 7] | (out[i + 8] << 8) | (out[i + 9] << 16);
    const auto extra = crc_extra(msgid);
    const std::size_t frame_bytes = frame_length(len, out[i + 2]);
    if (!extra || i + frame_bytes > out.size()) {
      ++i;
      continue;
    }
    const auto covered = std::span<const std::uint8_t>(out).subspan(i + 1, kHeaderSize - 1 + len);
    const std::uint16_t crc = crc_accumulate(*extra, crc16_mcrf4xx(covered));
    out[i + kHeaderSize + len] = static_cast<std::uint8_t>(crc & 0xFF);
    out[i + kHeaderSize + len + 1] = static_cast<std::uint8_t>(crc >> 8);
    i += frame_bytes;
  }
  return out;
}

void check_decode(std::span<const std::uint8_t> frame) {
  const auto message = decode(frame);
  if (!message) return;
  imud::fuzz::require(!message->gyro_valid || message->gyro_rad_s.allFinite());
  imud::fuzz::require(!message->accel_valid || message->accel_m_s2.allFinite());
  imud::fuzz::require(!message->mag_uT || message->mag_uT->allFinite());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imud;
  const auto bytes = fuzz::bytes_of(data, size);
  fuzz::run_serial_stream("mavlink", {}, bytes);
  check_decode(bytes);
  if (size == 0) return 0;
  const auto sealed = with_good_crcs(bytes.subspan(1));
  check_decode(sealed);
  std::vector<std::uint8_t> stream{data[0]};
  stream.insert(stream.end(), sealed.begin(), sealed.end());
  fuzz::run_serial_stream("mavlink", {}, stream);
  return 0;
}
