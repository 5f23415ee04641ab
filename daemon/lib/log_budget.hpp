#pragma once
// A budget of log lines for events a peer can cause at will (connections, bad requests): at most
// `lines_per_window` lines per window, and the first line after a quiet spell says how many were
// left out. A client connecting in a loop cannot fill the log or slow the loop down with it.

#include <chrono>
#include <cstdint>

namespace imud::daemon {

class LogBudget {
 public:
  using Clock = std::chrono::steady_clock;

  explicit LogBudget(int lines_per_window = 10, Clock::duration window = std::chrono::seconds(10))
      : lines_per_window_(lines_per_window), window_(window) {}

  /// True when this event may be logged. Otherwise it is counted as suppressed.
  bool allow(Clock::time_point now = Clock::now()) {
    if (now - window_start_ >= window_) {
      window_start_ = now;
      used_ = 0;
    }
    if (used_ < lines_per_window_) {
      ++used_;
      return true;
    }
    ++suppressed_;
    return false;
  }

  /// Events not logged since the last call (for "(N more not logged)"); resets the count.
  std::uint64_t take_suppressed() {
    const auto n = suppressed_;
    suppressed_ = 0;
    return n;
  }

 private:
  int lines_per_window_;
  Clock::duration window_;
  Clock::time_point window_start_{};
  int used_ = 0;
  std::uint64_t suppressed_ = 0;
};

}  // namespace imud::daemon
