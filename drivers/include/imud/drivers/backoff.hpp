#pragma once
// The one reconnect policy of imud: after a failed attempt wait first(), doubling after each further
// failure up to max(); a success starts again from first(). The default bounds, 0.1 s to 5 s, find a
// device that is plugged back in within about a tenth of a second, and cost one attempt (and at
// most one debug line) every 5 s for one that stays away. Used by the sources that reopen by
// themselves (serial, HID) and by the daemon's device runners for devices that cannot be opened.
// Not thread-safe: one per retry loop.

#include <algorithm>
#include <chrono>

namespace imud {

class Backoff {
 public:
  static constexpr std::chrono::milliseconds kDefaultFirst{100};
  static constexpr std::chrono::milliseconds kDefaultMax{5000};

  explicit Backoff(std::chrono::milliseconds first = kDefaultFirst, std::chrono::milliseconds max = kDefaultMax)
      : first_(first), max_(std::max(first, max)), next_(first) {}

  /// How long to wait before the next attempt; the wait after that is twice as long, up to max().
  std::chrono::milliseconds next() {
    const auto wait = next_;
    next_ = std::min(next_ * 2, max_);
    return wait;
  }
  /// After a success: the next wait is first() again.
  void reset() { next_ = first_; }

  std::chrono::milliseconds first() const { return first_; }
  std::chrono::milliseconds max() const { return max_; }

 private:
  std::chrono::milliseconds first_;
  std::chrono::milliseconds max_;
  std::chrono::milliseconds next_;
};

}  // namespace imud
