#include "mavlink/protocol.hpp"

#include "imud/drivers/mavlink/encoder.hpp"
#include "mavlink/framer.hpp"
#include "serial/chain_decoder.hpp"
#include "serial/option_text.hpp"

#include <array>

namespace imud::drivers::mavlink {

namespace {

constexpr std::array<std::string_view, 4> kKeys = {"mavlink_msgid", "mavlink_sysid", "mavlink_compid",
                                                   "mavlink_raw_imu"};

std::unique_ptr<SampleDecoder> make(const ProtocolOptions& options) {
  const Options o = parse_options(options.uri);
  return make_chain<MavlinkFramer>(
      kProtocol, MavlinkAssembler{o.assembler},
      [decode_options = o.decode](std::span<const std::uint8_t> f) { return decode(f, decode_options); },
      &describe_frame, ChainTraits{.assembler_miss_note = ", another IMU stream or no gyro"});
}

SimEncoder make_encoder() {
  return [seq = std::uint8_t{0}](const fusion::ImuSample& sample, std::vector<std::uint8_t>& out) mutable {
    const auto frame = encode_highres_imu(sample, {seq++, 1, 1});
    out.insert(out.end(), frame.begin(), frame.end());
  };
}

constexpr std::array<SimEncoding, 1> kEncodings{{{"mavlink", make_encoder}}};

}  // namespace

Options parse_options(const DeviceUri& uri) {
  Options o;
  if (auto v = uri.param("mavlink_msgid")) o.assembler.msgid = small_integer(uri, "mavlink_msgid", *v, 0xFFFFFF);
  if (auto v = uri.param("mavlink_sysid"))
    o.assembler.sysid = static_cast<std::uint8_t>(small_integer(uri, "mavlink_sysid", *v, 255));
  if (auto v = uri.param("mavlink_compid"))
    o.assembler.compid = static_cast<std::uint8_t>(small_integer(uri, "mavlink_compid", *v, 255));
  if (auto v = uri.param("mavlink_raw_imu"))
    o.decode.raw_imu = one_of(uri, "mavlink_raw_imu", *v, {"ardupilot", "counts"}) == 0 ? RawImuUnits::ardupilot
                                                                                         : RawImuUnits::counts;
  return o;
}

// MAVLink's CRC-16 is strong, but a stream holds messages of ids imud cannot check, whose bytes are
// scanned for starts that then fail their CRC: for protocol=auto only the distance counts.
const SerialProtocol kProtocol{
    .name = "mavlink",
    .option_keys = kKeys,
    .make_decoder = make,
    .weak_check = false,
    .usual_baud = "57600 or 115200",
    .enable_advice = "HIGHRES_IMU, SCALED_IMU*, RAW_IMU",
    .sim_encodings = kEncodings,
};

}  // namespace imud::drivers::mavlink
