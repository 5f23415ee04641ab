#pragma once
// For protocols without a device clock: turns host receive times, which USB buffering delivers in
// bursts (several samples in one read, the same receive time), into evenly spaced sample times.
//
// Model: sample n was measured at t0 + n·T and arrived at a_n ≥ t0 + n·T (buffering only ever
// delays). Over a sliding window of recent samples the period T is a least-squares fit of a_n on n
// and the offset is the lower envelope, min(a_n − n·T): the least-delayed sample of the window. The
// output never goes backwards (strictly increasing by ≥ 1 ns) and is never later than the arrival
// time, except by those 1 ns steps when it has caught up with a burst of equal arrival times. A gap much longer than the period (device paused, samples lost)
// starts a new fit.

#include <cstddef>
#include <cstdint>
#include <deque>

namespace imud::drivers {

struct HostTimeSmootherParams {
  std::size_t window_samples = 400;        // ~2 s at 200 Hz: long enough to average bursts out
  std::int64_t restart_gap_ns = 500'000'000;  // a silence this long starts over
};

class HostTimeSmoother {
 public:
  explicit HostTimeSmoother(HostTimeSmootherParams params = {}) : params_(params) {}

  /// The smoothed measurement time of the next sample, which arrived at `host_receive_ns`
  /// (non-decreasing across calls).
  std::int64_t smooth_ns(std::int64_t host_receive_ns);
  void reset();

  /// The fitted sample period (0 until two samples).
  double period_ns() const { return period_ns_; }

 private:
  struct Arrival {
    std::int64_t index;
    std::int64_t host_ns;
  };
  HostTimeSmootherParams params_;
  std::deque<Arrival> window_;
  std::int64_t next_index_ = 0;
  double period_ns_ = 0.0;
  bool has_output_ = false;
  std::int64_t last_out_ns_ = 0;
};

}  // namespace imud::drivers
