#pragma once
// The one way imud rate-limits a log line: a budget of `lines_per_window` lines per window for an
// event that can repeat at will (a peer connecting in a loop, a bad request, a bad frame, a dropped
// sample or message); the rest are counted, and the next line logged says how many were left out
// (not_logged()). A flood of events then costs a counter increment each, never a line each.
// Not thread-safe: one budget per thread, or a lock around it.

#include <chrono>
#include <cstdint>
#include <string>

namespace imud {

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

  /// " (N similar lines not logged)" when events were held back since the last line, else "";
  /// resets the count. For the end of the line allow() let through.
  std::string not_logged() {
    const auto n = take_suppressed();
    return n == 0 ? std::string() : " (" + std::to_string(n) + " similar lines not logged)";
  }

 private:
  int lines_per_window_;
  Clock::duration window_;
  Clock::time_point window_start_{};
  int used_ = 0;
  std::uint64_t suppressed_ = 0;
};

}  // namespace imud
