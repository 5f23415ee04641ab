#pragma once
// The serial protocols imud speaks, and the per-protocol chain framer → decoder → assembler (→ host
// time smoother for WitMotion, which has no device clock) behind one interface: bytes in, samples out.

#include "imud/drivers/device_uri.hpp"
#include "imud/drivers/framer.hpp"
#include "imud/drivers/mavlink/assembler.hpp"
#include "imud/drivers/witmotion/decoder.hpp"
#include "imud/drivers/ximu3/assembler.hpp"
#include "imud/fusion/imu_sample.hpp"

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace imud::drivers {

enum class Protocol { witmotion, mavlink, ximu3 };

std::string_view protocol_name(Protocol p);
/// "witmotion", "mavlink", "ximu3"; nullopt otherwise.
std::optional<Protocol> parse_protocol(std::string_view name);

struct ProtocolOptions {
  witmotion::DecodeOptions witmotion;
  mavlink::AssemblerOptions mavlink;
  mavlink::DecodeOptions mavlink_decode;
  ximu3::AssemblerOptions ximu3;
  bool smooth_host_time = true;  // WitMotion only: see HostTimeSmoother
};

/// Reads the protocol options of a serial URI (accel_range_g, gyro_range_dps, quaternion=wxyz|xyzw,
/// mag_uT_per_count, mavlink_msgid, mavlink_sysid, mavlink_compid, mavlink_raw_imu=ardupilot|counts,
/// mag_uT_per_unit, smooth=0|1) and
/// leaves the others alone. Throws std::invalid_argument naming the URI for bad values.
ProtocolOptions parse_protocol_options(const DeviceUri& uri);
/// The parameter names parse_protocol_options reads.
bool is_protocol_option(std::string_view key);

struct DecoderCounters {
  std::uint64_t valid_frames = 0;    // frames that passed the checksum and decoded
  std::uint64_t decode_errors = 0;   // frames the decoder rejected (other than unsupported ones)
  std::uint64_t unsupported = 0;     // valid frames of messages imud does not use
  std::uint64_t samples = 0;
};

/// Valid frames that gave no sample, by what they are ("MAVLink 2 HEARTBEAT (0)", "WitMotion
/// 0x56"): what a stream that yields no samples holds instead.
using FrameTally = std::map<std::string, std::uint64_t>;

class SampleDecoder {
 public:
  virtual ~SampleDecoder() = default;
  /// Bytes as read, with the host time of the read.
  virtual void feed(std::span<const std::uint8_t> bytes, std::int64_t host_receive_ns) = 0;
  /// The next completed sample; false when more bytes are needed.
  virtual bool next_sample(fusion::ImuSample& sample) = 0;
  virtual void reset() = 0;
  virtual Protocol protocol() const = 0;
  virtual const FramerCounters& framer_counters() const = 0;
  const DecoderCounters& counters() const { return counters_; }
  const FrameTally& unused_frames() const { return unused_; }

 protected:
  /// At most this many kinds are told apart; the rest are counted as "other frames".
  static constexpr std::size_t kMaxTallyKinds = 32;
  void tally_unused(std::string kind) {
    if (unused_.size() >= kMaxTallyKinds && !unused_.contains(kind)) kind = "other frames";
    ++unused_[kind];
  }

  DecoderCounters counters_;
  FrameTally unused_;
};

std::unique_ptr<SampleDecoder> make_sample_decoder(Protocol protocol, const ProtocolOptions& options = {});

}  // namespace imud::drivers
