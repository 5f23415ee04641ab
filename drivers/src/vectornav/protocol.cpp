#include "vectornav/protocol.hpp"

#include "imud/drivers/vectornav/encoder.hpp"
#include "serial/chain_decoder.hpp"
#include "vectornav/decoder.hpp"
#include "vectornav/framer.hpp"

#include <array>

namespace imud::drivers::vectornav {

namespace {

/// One sample per $VNYMR or $VNIMU line. ASCII output carries no time: the sample's is the host
/// receive time, smoothed (ChainTraits::smooth_host_time).
struct Assembler {
  std::optional<fusion::ImuSample> add(const Message& m, std::int64_t host_receive_ns) {
    fusion::ImuSample s;
    s.timestamp_ns = host_receive_ns;
    s.host_receive_ns = host_receive_ns;
    s.gyro_rad_s = m.gyro_rad_s;
    s.accel_m_s2 = m.accel_m_s2;
    s.mag_uT = m.mag_uT;
    s.device_q_world_body_wxyz = m.device_q_enu_flu_wxyz;
    return s;
  }
  void reset() {}
};

std::unique_ptr<SampleDecoder> make(const ProtocolOptions&) {
  return make_chain<VectornavFramer>(kProtocol, Assembler{}, [](std::span<const std::uint8_t> f) { return decode(f); },
                                     &describe_frame, ChainTraits{.smooth_host_time = true});
}

SimEncoder make_encoder() {
  return [encoder = YmrEncoder{}](const fusion::ImuSample& sample, std::vector<std::uint8_t>& out) mutable {
    encoder.encode(sample, out);
  };
}

constexpr std::array<SimEncoding, 1> kEncodings{{{"vectornav", make_encoder}}};

}  // namespace

const SerialProtocol kProtocol{
    .name = "vectornav",
    .option_keys = {},
    .make_decoder = make,
    .weak_check = true,  // an 8-bit XOR (or CRC-16) on text lines
    .usual_baud = "115200",
    .enable_advice = "VNYMR or VNIMU asynchronous output (register 6)",
    .sim_encodings = kEncodings,
};

}  // namespace imud::drivers::vectornav
