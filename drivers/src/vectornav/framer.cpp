#include "vectornav/framer.hpp"

#include "vectornav/decoder.hpp"

#include <algorithm>
#include <string_view>

namespace imud::drivers::vectornav {

std::optional<std::span<const std::uint8_t>> VectornavFramer::next_frame() {
  while (queue_.size() > 0) {
    const auto v = queue_.view();
    if (v[0] != '$') {
      queue_.consume(1);
      ++counters_.skipped_bytes;
      continue;
    }
    const auto end = std::find(v.begin() + 1, v.end(), std::uint8_t{'\n'});
    // Another '$' before the end: this start was not a line's (a cut line, or noise).
    const auto next_start = std::find(v.begin() + 1, end, std::uint8_t{'$'});
    if (next_start != end) {
      const auto n = static_cast<std::size_t>(next_start - v.begin());
      queue_.consume(n);
      counters_.skipped_bytes += n;
      continue;
    }
    if (end == v.end()) {
      if (v.size() > kMaxLine) {
        queue_.consume(1);
        ++counters_.skipped_bytes;
        continue;
      }
      return std::nullopt;
    }
    std::size_t length = static_cast<std::size_t>(end - v.begin());
    const std::size_t consumed = length + 1;
    if (length > 0 && v[length - 1] == '\r') --length;
    const auto line = v.first(length);
    queue_.consume(consumed);  // the span stays valid: consume only moves the head
    if (length > kMaxLine) {
      counters_.skipped_bytes += consumed;
      continue;
    }
    if (!checksum_ok(std::string_view(reinterpret_cast<const char*>(line.data()), line.size()))) {
      ++counters_.bad_checksums;
      continue;
    }
    ++counters_.frames;
    return line;
  }
  return std::nullopt;
}

}  // namespace imud::drivers::vectornav
