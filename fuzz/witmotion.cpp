// WitMotion: the whole serial path on the input as a byte stream, and the pure decoder on the input
// as one frame (any length: only 11-byte frames with a good sum may decode); then the stream again
// with every frame's sum made right, so the assembler sees many more frames than random bytes give.

#include "serial_stream.hpp"

#include "witmotion/decoder.hpp"
#include "witmotion/protocol.hpp"

#include <array>
#include <variant>
#include <vector>

namespace {

bool message_is_finite(const imud::drivers::witmotion::Message& message) {
  using namespace imud::drivers::witmotion;
  if (const auto* a = std::get_if<Accel>(&message)) return a->accel_m_s2.allFinite();
  if (const auto* g = std::get_if<Gyro>(&message)) return g->gyro_rad_s.allFinite();
  if (const auto* m = std::get_if<Mag>(&message)) return !m->mag_uT || m->mag_uT->allFinite();
  return true;
}

/// Writes the right sum into every 11 bytes that start at a 0x55, scanning on after each frame.
std::vector<std::uint8_t> with_good_sums(std::span<const std::uint8_t> in) {
  using namespace imud::drivers::witmotion;
  std::vector<std::uint8_t> out(in.begin(), in.end());
  for (std::size_t i = 0; i + kFrameSize <= out.size();) {
    if (out[i] != kStartByte) {
      ++i;
      continue;
    }
    out[i + kFrameSize - 1] = checksum(std::span<const std::uint8_t>(out).subspan(i, kFrameSize - 1));
    i += kFrameSize;
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imud;
  const auto bytes = fuzz::bytes_of(data, size);
  // The options that change how counts become SI, picked by the first byte's top bits.
  static const std::array<drivers::ProtocolOptions, 4> choices = {
      drivers::ProtocolOptions{},
      drivers::parse_protocol_options(drivers::parse_device_uri("serial:fuzz?quaternion=xyzw")),
      drivers::parse_protocol_options(drivers::parse_device_uri("serial:fuzz?mag_uT_per_count=0.0667")),
      drivers::parse_protocol_options(drivers::parse_device_uri("serial:fuzz?mag_uT_per_count=0.0667&quaternion=xyzw")),
  };
  const auto& options = choices[size > 0 ? (data[0] >> 6) : 0];
  fuzz::run_serial_stream("witmotion", options, bytes);

  const auto message = drivers::witmotion::decode(bytes, drivers::witmotion::parse_options(options.uri).decode);
  if (message) {
    fuzz::require(size == drivers::witmotion::kFrameSize);
    fuzz::require(message_is_finite(*message));
  }
  if (size > 0) fuzz::run_serial_stream("witmotion", options, with_good_sums(bytes));
  return 0;
}
