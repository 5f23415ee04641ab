#include "bno08x_rvc/protocol.hpp"

#include "bno08x_rvc/assembler.hpp"
#include "bno08x_rvc/framer.hpp"
#include "imud/drivers/bno08x_rvc/encoder.hpp"
#include "serial/chain_decoder.hpp"

#include <array>

namespace imud::drivers::bno08x_rvc {

namespace {

std::unique_ptr<SampleDecoder> make(const ProtocolOptions&) {
  return make_chain<RvcFramer>(kProtocol, RvcAssembler{}, [](std::span<const std::uint8_t> f) { return decode(f); },
                               &describe_frame);
}

SimEncoder make_encoder() {
  return [encoder = RvcEncoder{}](const fusion::ImuSample& sample, std::vector<std::uint8_t>& out) mutable {
    encoder.encode(sample, out);
  };
}

constexpr std::array<SimEncoding, 1> kEncodings{{{"bno08x-rvc", make_encoder}}};

}  // namespace

const SerialProtocol kProtocol{
    .name = "bno08x-rvc",
    .option_keys = {},
    .make_decoder = make,
    .weak_check = true,  // an 8-bit sum
    .usual_baud = "115200",
    .enable_advice = "",
    .sim_encodings = kEncodings,
};

}  // namespace imud::drivers::bno08x_rvc
