#include "imud/drivers/protocol.hpp"

#include "imud/drivers/host_time_smoother.hpp"
#include "imud/drivers/mavlink/framer.hpp"
#include "imud/drivers/witmotion/assembler.hpp"
#include "imud/drivers/witmotion/framer.hpp"
#include "imud/drivers/ximu3/framer.hpp"

#include <array>
#include <cmath>
#include <deque>
#include <stdexcept>

namespace imud::drivers {

std::string_view protocol_name(Protocol p) {
  switch (p) {
    case Protocol::witmotion: return "witmotion";
    case Protocol::mavlink: return "mavlink";
    case Protocol::ximu3: return "ximu3";
  }
  return "?";
}

std::optional<Protocol> parse_protocol(std::string_view name) {
  for (const auto p : {Protocol::witmotion, Protocol::mavlink, Protocol::ximu3})
    if (protocol_name(p) == name) return p;
  return std::nullopt;
}

namespace {

constexpr std::array kOptionKeys = {"accel_range_g", "gyro_range_dps", "quaternion",    "mag_uT_per_count", "mavlink_msgid",
                                    "mavlink_sysid", "mavlink_compid", "mag_uT_per_unit", "smooth", "mavlink_raw_imu"};

double positive_number(const DeviceUri& uri, const std::string& key, const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v) || v <= 0)
    throw std::invalid_argument("device '" + uri.text + "': " + key + "=" + text + " is not a positive number");
  return v;
}

unsigned small_integer(const DeviceUri& uri, const std::string& key, const std::string& text, unsigned max) {
  const double v = positive_number(uri, key, text);
  if (v != std::floor(v) || v > max)
    throw std::invalid_argument("device '" + uri.text + "': " + key + "=" + text + " is not an integer 1…" + std::to_string(max));
  return static_cast<unsigned>(v);
}

/// Framer → decode → assembler, with the per-protocol pieces as template parameters. `describe`
/// names a valid frame that is not used (for FrameTally).
template <class FramerT, class AssemblerT, class DecodeFn>
class ChainDecoder final : public SampleDecoder {
 public:
  using DescribeFn = std::string (*)(std::span<const std::uint8_t>);
  ChainDecoder(Protocol protocol, AssemblerT assembler, DecodeFn decode, bool smooth, DescribeFn describe)
      : protocol_(protocol), assembler_(std::move(assembler)), decode_(decode), smooth_(smooth), describe_(describe) {}

  void feed(std::span<const std::uint8_t> bytes, std::int64_t host_receive_ns) override {
    framer_.feed(bytes);
    while (const auto frame = framer_.next_frame()) {
      const auto decoded = decode_(*frame);
      if (!decoded) {
        ++(decoded.error() == DecodeError::unsupported_message ? counters_.unsupported : counters_.decode_errors);
        if (decoded.error() == DecodeError::unsupported_message) tally_unused(describe_(*frame));
        if (decoded.error() == DecodeError::unsupported_message && protocol_ != Protocol::ximu3)
          ++counters_.valid_frames;  // checksummed frames of other messages still identify the protocol
        continue;
      }
      ++counters_.valid_frames;
      if (auto sample = assembler_.add(*decoded, host_receive_ns)) {
        if (smooth_) sample->timestamp_ns = smoother_.smooth_ns(sample->host_receive_ns);
        ready_.push_back(*sample);
        ++counters_.samples;
      } else if (protocol_ == Protocol::mavlink) {
        // An IMU message of a stream the assembler does not follow (or without gyro); WitMotion's
        // frames make no sample until their group is complete, which is normal.
        tally_unused(describe_(*frame) + ", another IMU stream or no gyro");
      }
    }
  }
  bool next_sample(fusion::ImuSample& sample) override {
    if (ready_.empty()) return false;
    sample = ready_.front();
    ready_.pop_front();
    return true;
  }
  void reset() override {
    framer_.reset();
    assembler_.reset();
    smoother_.reset();
    ready_.clear();
  }
  Protocol protocol() const override { return protocol_; }
  const FramerCounters& framer_counters() const override { return framer_.counters(); }

 private:
  Protocol protocol_;
  FramerT framer_;
  AssemblerT assembler_;
  DecodeFn decode_;
  bool smooth_;
  DescribeFn describe_;
  HostTimeSmoother smoother_;
  std::deque<fusion::ImuSample> ready_;
};

template <class FramerT, class AssemblerT, class DecodeFn>
std::unique_ptr<SampleDecoder> make_chain(Protocol p, AssemblerT assembler, DecodeFn decode, bool smooth,
                                          std::string (*describe)(std::span<const std::uint8_t>)) {
  return std::make_unique<ChainDecoder<FramerT, AssemblerT, DecodeFn>>(p, std::move(assembler), decode, smooth, describe);
}

std::string describe_ximu3(std::span<const std::uint8_t> frame) {
  if (frame.empty()) return "x-IMU3 empty line";
  if (frame[0] >= 0x80) return "x-IMU3 binary '" + std::string(1, static_cast<char>(frame[0] - 0x80)) + "'";
  if (frame[0] == '{') return "x-IMU3 JSON";
  if (frame[0] >= 0x20 && frame[0] < 0x7F) return "x-IMU3 '" + std::string(1, static_cast<char>(frame[0])) + "'";
  return "x-IMU3 line";
}

}  // namespace

bool is_protocol_option(std::string_view key) {
  for (const auto* k : kOptionKeys)
    if (key == k) return true;
  return false;
}

ProtocolOptions parse_protocol_options(const DeviceUri& uri) {
  ProtocolOptions o;
  if (auto v = uri.param("accel_range_g")) o.witmotion.accel_range_g = positive_number(uri, "accel_range_g", *v);
  if (auto v = uri.param("gyro_range_dps")) o.witmotion.gyro_range_deg_s = positive_number(uri, "gyro_range_dps", *v);
  if (auto v = uri.param("quaternion")) {
    if (*v == "wxyz") o.witmotion.quaternion_order = witmotion::QuaternionOrder::wxyz;
    else if (*v == "xyzw") o.witmotion.quaternion_order = witmotion::QuaternionOrder::xyzw;
    else throw std::invalid_argument("device '" + uri.text + "': quaternion=" + *v + " (expected wxyz or xyzw)");
  }
  if (auto v = uri.param("mag_uT_per_count")) o.witmotion.mag_uT_per_count = positive_number(uri, "mag_uT_per_count", *v);
  if (auto v = uri.param("mavlink_msgid")) o.mavlink.msgid = small_integer(uri, "mavlink_msgid", *v, 0xFFFFFF);
  if (auto v = uri.param("mavlink_sysid"))
    o.mavlink.sysid = static_cast<std::uint8_t>(small_integer(uri, "mavlink_sysid", *v, 255));
  if (auto v = uri.param("mavlink_compid"))
    o.mavlink.compid = static_cast<std::uint8_t>(small_integer(uri, "mavlink_compid", *v, 255));
  if (auto v = uri.param("mavlink_raw_imu")) {
    if (*v == "ardupilot") o.mavlink_decode.raw_imu = mavlink::RawImuUnits::ardupilot;
    else if (*v == "counts") o.mavlink_decode.raw_imu = mavlink::RawImuUnits::counts;
    else throw std::invalid_argument("device '" + uri.text + "': mavlink_raw_imu=" + *v + " (expected ardupilot or counts)");
  }
  if (auto v = uri.param("mag_uT_per_unit")) o.ximu3.mag_uT_per_unit = positive_number(uri, "mag_uT_per_unit", *v);
  if (auto v = uri.param("smooth")) {
    if (*v != "0" && *v != "1") throw std::invalid_argument("device '" + uri.text + "': smooth=" + *v + " (expected 0 or 1)");
    o.smooth_host_time = *v == "1";
  }
  return o;
}

std::unique_ptr<SampleDecoder> make_sample_decoder(Protocol protocol, const ProtocolOptions& options) {
  switch (protocol) {
    case Protocol::witmotion: {
      const auto decode_options = options.witmotion;
      return make_chain<witmotion::WitmotionFramer>(
          protocol, witmotion::WitmotionAssembler{},
          [decode_options](std::span<const std::uint8_t> f) { return witmotion::decode(f, decode_options); },
          options.smooth_host_time, &witmotion::describe_frame);
    }
    case Protocol::mavlink: {
      const auto decode_options = options.mavlink_decode;
      return make_chain<mavlink::MavlinkFramer>(
          protocol, mavlink::MavlinkAssembler{options.mavlink},
          [decode_options](std::span<const std::uint8_t> f) { return mavlink::decode(f, decode_options); }, false,
          &mavlink::describe_frame);
    }
    case Protocol::ximu3:
      return make_chain<ximu3::Ximu3Framer>(
          protocol, ximu3::Ximu3Assembler{options.ximu3},
          [](std::span<const std::uint8_t> f) { return ximu3::decode(f); }, false, &describe_ximu3);
  }
  throw std::invalid_argument("unknown protocol");
}

}  // namespace imud::drivers
