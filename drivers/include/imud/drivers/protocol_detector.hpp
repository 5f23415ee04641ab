#pragma once
// protocol=auto: feeds the first bytes of a stream to every protocol's decoder and picks the first
// that finds kFramesToDecide valid frames (checksummed frames for WitMotion and MAVLink, lines that
// decode for x-IMU3). Bytes are fed one at a time so "first" is exact when two protocols
// share a stream. The winner's decoder is handed over with its state, so no sample is lost.

#include "imud/drivers/protocol.hpp"

#include <memory>
#include <optional>
#include <vector>

namespace imud::drivers {

class ProtocolDetector {
 public:
  static constexpr std::uint64_t kFramesToDecide = 3;

  explicit ProtocolDetector(const ProtocolOptions& options = {});

  /// Returns the protocol once decided (and on every later call).
  std::optional<Protocol> feed(std::span<const std::uint8_t> bytes, std::int64_t host_receive_ns);
  /// The winner's decoder (with the samples it has already made); call once, after a decision.
  std::unique_ptr<SampleDecoder> take_decoder();
  void reset();
  std::uint64_t bytes_seen() const { return bytes_seen_; }

 private:
  ProtocolOptions options_;
  std::vector<std::unique_ptr<SampleDecoder>> candidates_;
  std::optional<std::size_t> winner_;
  std::uint64_t bytes_seen_ = 0;
};

}  // namespace imud::drivers
