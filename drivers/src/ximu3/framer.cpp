#include "ximu3/framer.hpp"

#include <algorithm>

namespace imud::drivers::ximu3 {

namespace {
constexpr std::uint8_t kLf = 0x0A;
constexpr std::uint8_t kEscape = 0xDB;
}  // namespace

std::optional<std::span<const std::uint8_t>> Ximu3Framer::next_frame() {
  while (true) {
    const auto bytes = queue_.view();
    const auto from = bytes.begin() + static_cast<std::ptrdiff_t>(std::min(scanned_, bytes.size()));
    const auto lf = std::find(from, bytes.end(), kLf);
    if (lf == bytes.end()) {
      scanned_ = bytes.size();
      if (bytes.size() > kMaxMessage) {  // no end in sight: not a message
        counters_.skipped_bytes += bytes.size();
        queue_.consume(bytes.size());
        scanned_ = 0;
      }
      return std::nullopt;
    }
    const auto length = static_cast<std::size_t>(lf - bytes.begin());
    const auto raw = bytes.first(length);
    queue_.consume(length + 1);
    scanned_ = 0;
    if (length == 0) continue;  // empty line (CR LF pairs leave none; a lone LF is harmless)
    if (length > kMaxMessage) {
      counters_.skipped_bytes += length + 1;
      continue;
    }
    if (raw[0] < 0x80) {
      ++counters_.frames;
      return raw;
    }
    message_.clear();
    bool bad_escape = false;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] != kEscape) {
        message_.push_back(raw[i]);
      } else if (i + 1 < raw.size() && (raw[i + 1] == 0xDC || raw[i + 1] == 0xDD)) {
        message_.push_back(raw[i + 1] == 0xDC ? kLf : kEscape);
        ++i;
      } else {
        bad_escape = true;
        break;
      }
    }
    if (bad_escape) {
      ++counters_.bad_checksums;
      continue;
    }
    ++counters_.frames;
    return std::span<const std::uint8_t>(message_);
  }
}

}  // namespace imud::drivers::ximu3
