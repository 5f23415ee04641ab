#pragma once
// A serial protocol's decoding chain (framer → decoder → assembler, → host time smoother where the
// protocol has no device clock) behind one interface: bytes in, samples out. Made by the protocol's
// SerialProtocol entry (serial_protocol.hpp).

#include "imud/drivers/framer.hpp"
#include "imud/drivers/serial/serial_protocol.hpp"
#include "imud/fusion/imu_sample.hpp"

#include <cstdint>
#include <map>
#include <span>
#include <string>

namespace imud::drivers {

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
  virtual const SerialProtocol& protocol() const = 0;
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

}  // namespace imud::drivers
