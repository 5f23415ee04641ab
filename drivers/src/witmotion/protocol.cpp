#include "witmotion/protocol.hpp"

#include "imud/drivers/witmotion/encoder.hpp"
#include "serial/chain_decoder.hpp"
#include "serial/option_text.hpp"
#include "witmotion/assembler.hpp"
#include "witmotion/framer.hpp"

#include <array>

namespace imud::drivers::witmotion {

namespace {

constexpr std::array<std::string_view, 5> kKeys = {"accel_range_g", "gyro_range_dps", "quaternion",
                                                   "mag_uT_per_count", "smooth"};

std::unique_ptr<SampleDecoder> make(const ProtocolOptions& options) {
  const Options o = parse_options(options.uri);
  return make_chain<WitmotionFramer>(
      kProtocol, WitmotionAssembler{}, [decode_options = o.decode](std::span<const std::uint8_t> f) { return decode(f, decode_options); },
      &describe_frame, ChainTraits{.smooth_host_time = o.smooth_host_time});
}

SimEncoder make_encoder() {
  return [](const fusion::ImuSample& sample, std::vector<std::uint8_t>& out) { encode_sample(sample, {}, out); };
}

constexpr std::array<SimEncoding, 1> kEncodings{{{"witmotion", make_encoder}}};

}  // namespace

Options parse_options(const DeviceUri& uri) {
  Options o;
  if (auto v = uri.param("accel_range_g")) o.decode.accel_range_g = positive_number(uri, "accel_range_g", *v);
  if (auto v = uri.param("gyro_range_dps")) o.decode.gyro_range_deg_s = positive_number(uri, "gyro_range_dps", *v);
  if (auto v = uri.param("quaternion"))
    o.decode.quaternion_order = one_of(uri, "quaternion", *v, {"wxyz", "xyzw"}) == 0 ? QuaternionOrder::wxyz : QuaternionOrder::xyzw;
  if (auto v = uri.param("mag_uT_per_count")) o.decode.mag_uT_per_count = positive_number(uri, "mag_uT_per_count", *v);
  if (auto v = uri.param("smooth")) o.smooth_host_time = one_of(uri, "smooth", *v, {"0", "1"}) == 1;
  return o;
}

const SerialProtocol kProtocol{
    .name = "witmotion",
    .option_keys = kKeys,
    .make_decoder = make,
    .weak_check = true,
    .usual_baud = "9600 or 115200",
    .enable_advice = "acceleration and angular velocity output",
    .sim_encodings = kEncodings,
};

}  // namespace imud::drivers::witmotion
