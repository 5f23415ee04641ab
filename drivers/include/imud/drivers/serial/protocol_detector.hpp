#pragma once
// protocol=auto: feeds the first bytes of a stream to every protocol's decoder and picks the first
// that finds kFramesToDecide valid frames in a row: at most kMaxBytesBetweenFrames apart (a device
// sends frames all the time; noise passes a check now and then, far apart) and, for the protocols
// with weak checks, no bad checksum or undecodable frame between them (checksummed frames for
// MAVLink; for WitMotion frames its framer has already seen follow one another back to back,
// witmotion/framer.hpp; lines that decode for x-IMU3). Bytes are
// fed one at a time so "first" is exact when two protocols share a stream. The winner's decoder is
// handed over with its state, so no sample is lost. Which checks are weak is each protocol's
// SerialProtocol::weak_check.

#include "imud/drivers/serial/sample_decoder.hpp"

#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace imud::drivers {

class ProtocolDetector {
 public:
  static constexpr std::uint64_t kFramesToDecide = 3;
  static constexpr std::uint64_t kMaxBytesBetweenFrames = 2048;

  explicit ProtocolDetector(const ProtocolOptions& options = {});

  /// Returns the protocol once decided (and on every later call), nullptr before.
  const SerialProtocol* feed(std::span<const std::uint8_t> bytes, std::int64_t host_receive_ns);
  /// The winner's decoder (with the samples it has already made); call once, after a decision.
  std::unique_ptr<SampleDecoder> take_decoder();
  void reset();
  std::uint64_t bytes_seen() const { return bytes_seen_; }
  /// Every protocol's decoder while undecided (for StreamDiagnosis).
  const std::vector<std::unique_ptr<SampleDecoder>>& candidates() const { return candidates_; }

 private:
  ProtocolOptions options_;
  std::vector<std::unique_ptr<SampleDecoder>> candidates_;
  struct Streak {
    std::uint64_t valid = 0, faults = 0, in_a_row = 0, bytes_since_valid = 0;
  };
  std::vector<Streak> streaks_;  // per candidate
  std::optional<std::size_t> winner_;
  std::uint64_t bytes_seen_ = 0;
};

}  // namespace imud::drivers
