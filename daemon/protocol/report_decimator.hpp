#pragma once
// A client's maximum report rate ("rate":HZ in WATCH), per device. Decimates in sample time, so a
// replay at any speed keeps the same reports, and the average rate is exactly the one asked for:
// the due time advances by whole intervals. Shared by the TCP and the WebSocket clients.

#include <cmath>
#include <cstdint>
#include <vector>

namespace imud::daemon {

class ReportDecimator {
 public:
  explicit ReportDecimator(std::size_t device_count) : next_due_ns_(device_count, 0), started_(device_count, false) {}

  /// Whether the report of `device` stamped `t_ns` goes out at `rate_hz` (≤ 0: every report).
  bool due(std::size_t device, std::int64_t t_ns, double rate_hz) {
    if (rate_hz <= 0 || device >= next_due_ns_.size()) return true;
    const auto interval_ns = static_cast<std::int64_t>(std::llround(1e9 / rate_hz));
    std::int64_t& next = next_due_ns_[device];
    if (!started_[device] || t_ns < next - interval_ns) {  // first report, or time went back: start over
      started_[device] = true;
      next = t_ns;
    }
    if (t_ns < next) return false;
    next += interval_ns;
    if (next <= t_ns) next = t_ns + interval_ns;  // fell behind: restart
    return true;
  }
  /// The next report of every device goes out (a new rate, or streaming starts again).
  void restart() { started_.assign(started_.size(), false); }

 private:
  std::vector<std::int64_t> next_due_ns_;
  std::vector<bool> started_;
};

}  // namespace imud::daemon
