#include "ximu3/protocol.hpp"

#include "imud/drivers/ximu3/encoder.hpp"
#include "serial/chain_decoder.hpp"
#include "serial/option_text.hpp"
#include "ximu3/framer.hpp"

#include <array>

namespace imud::drivers::ximu3 {

namespace {

constexpr std::array<std::string_view, 1> kKeys = {"mag_uT_per_unit"};

// The simulator's magnetometer in arbitrary units: 1 a.u. = 50 µT keeps them near 1 (read back with
// mag_uT_per_unit=50).
constexpr double kSimMag_uT_per_unit = 50.0;

std::string describe(std::span<const std::uint8_t> frame) {
  if (frame.empty()) return "x-IMU3 empty line";
  if (frame[0] >= 0x80) return "x-IMU3 binary '" + std::string(1, static_cast<char>(frame[0] - 0x80)) + "'";
  if (frame[0] == '{') return "x-IMU3 JSON";
  if (frame[0] >= 0x20 && frame[0] < 0x7F) return "x-IMU3 '" + std::string(1, static_cast<char>(frame[0])) + "'";
  return "x-IMU3 line";
}

std::unique_ptr<SampleDecoder> make(const ProtocolOptions& options) {
  // A "valid" x-IMU3 frame is a line that parses, which noise makes easily: only decoded messages
  // count for detection, not lines of other kinds.
  return make_chain<Ximu3Framer>(
      kProtocol, Ximu3Assembler{parse_options(options.uri)}, [](std::span<const std::uint8_t> f) { return decode(f); },
      &describe, ChainTraits{.unsupported_frames_identify = false});
}

template <Encoding E>
SimEncoder make_encoder() {
  return [](const fusion::ImuSample& sample, std::vector<std::uint8_t>& out) {
    encode_sample(sample, E, kSimMag_uT_per_unit, out);
  };
}

constexpr std::array<SimEncoding, 2> kEncodings{{{"ximu3", make_encoder<Encoding::ascii>}, {"ximu3-binary", make_encoder<Encoding::binary>}}};

}  // namespace

AssemblerOptions parse_options(const DeviceUri& uri) {
  AssemblerOptions o;
  if (auto v = uri.param("mag_uT_per_unit")) o.mag_uT_per_unit = positive_number(uri, "mag_uT_per_unit", *v);
  return o;
}

const SerialProtocol kProtocol{
    .name = "ximu3",
    .option_keys = kKeys,
    .make_decoder = make,
    .weak_check = true,
    .usual_baud = "any over USB",
    .enable_advice = "",
    .sim_encodings = kEncodings,
};

}  // namespace imud::drivers::ximu3
