#include "imud/drivers/protocol_detector.hpp"

namespace imud::drivers {

ProtocolDetector::ProtocolDetector(const ProtocolOptions& options) : options_(options) { reset(); }

void ProtocolDetector::reset() {
  candidates_.clear();
  for (const auto p : {Protocol::witmotion, Protocol::mavlink, Protocol::ximu3})
    candidates_.push_back(make_sample_decoder(p, options_));
  winner_.reset();
  bytes_seen_ = 0;
}

std::optional<Protocol> ProtocolDetector::feed(std::span<const std::uint8_t> bytes, std::int64_t host_receive_ns) {
  if (winner_) {
    if (candidates_[*winner_]) candidates_[*winner_]->feed(bytes, host_receive_ns);
    return candidates_[*winner_] ? std::optional(candidates_[*winner_]->protocol()) : std::nullopt;
  }
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    ++bytes_seen_;
    for (std::size_t c = 0; c < candidates_.size(); ++c) {
      candidates_[c]->feed(bytes.subspan(i, 1), host_receive_ns);
      if (candidates_[c]->counters().valid_frames >= kFramesToDecide) {
        winner_ = c;
        candidates_[c]->feed(bytes.subspan(i + 1), host_receive_ns);  // the rest goes to the winner only
        return candidates_[c]->protocol();
      }
    }
  }
  return std::nullopt;
}

std::unique_ptr<SampleDecoder> ProtocolDetector::take_decoder() {
  if (!winner_) return nullptr;
  return std::move(candidates_[*winner_]);
}

}  // namespace imud::drivers
