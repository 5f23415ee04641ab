#include "imud/drivers/serial/protocol_detector.hpp"

namespace imud::drivers {

ProtocolDetector::ProtocolDetector(const ProtocolOptions& options) : options_(options) { reset(); }

void ProtocolDetector::reset() {
  candidates_.clear();
  for (const auto* p : serial_protocols()) candidates_.push_back(make_sample_decoder(*p, options_));
  winner_.reset();
  bytes_seen_ = 0;
  streaks_.assign(candidates_.size(), Streak{});
}

const SerialProtocol* ProtocolDetector::feed(std::span<const std::uint8_t> bytes, std::int64_t host_receive_ns) {
  if (winner_) {
    if (candidates_[*winner_]) candidates_[*winner_]->feed(bytes, host_receive_ns);
    return candidates_[*winner_] ? &candidates_[*winner_]->protocol() : nullptr;
  }
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    ++bytes_seen_;
    for (std::size_t c = 0; c < candidates_.size(); ++c) {
      candidates_[c]->feed(bytes.subspan(i, 1), host_receive_ns);
      // Valid frames count only in a row: a bad checksum or a frame that does not decode between
      // them starts the count again (noise makes those; a device's stream hardly ever).
      const auto& counters = candidates_[c]->counters();
      Streak& streak = streaks_[c];
      const bool weak_check = candidates_[c]->protocol().weak_check;
      const std::uint64_t faults =
          weak_check ? counters.decode_errors + candidates_[c]->framer_counters().bad_checksums : 0;
      if (faults != streak.faults || ++streak.bytes_since_valid > kMaxBytesBetweenFrames) {
        streak.faults = faults;
        streak.in_a_row = 0;
      }
      if (counters.valid_frames != streak.valid) {
        streak.in_a_row += counters.valid_frames - streak.valid;
        streak.valid = counters.valid_frames;
        streak.bytes_since_valid = 0;
      }
      if (streak.in_a_row >= kFramesToDecide) {
        winner_ = c;
        candidates_[c]->feed(bytes.subspan(i + 1), host_receive_ns);  // the rest goes to the winner only
        return &candidates_[c]->protocol();
      }
    }
  }
  return nullptr;
}

std::unique_ptr<SampleDecoder> ProtocolDetector::take_decoder() {
  if (!winner_) return nullptr;
  return std::move(candidates_[*winner_]);
}

}  // namespace imud::drivers
