#include "imud/drivers/host_time_smoother.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace imud::drivers {

void HostTimeSmoother::reset() {
  window_.clear();
  next_index_ = 0;
  period_ns_ = 0.0;
  has_output_ = false;
}

std::int64_t HostTimeSmoother::smooth_ns(std::int64_t host_receive_ns) {
  if (!window_.empty() && host_receive_ns - window_.back().host_ns > params_.restart_gap_ns) {
    window_.clear();
    next_index_ = 0;
  }
  window_.push_back({next_index_++, host_receive_ns});
  while (window_.size() > std::max<std::size_t>(params_.window_samples, 2)) window_.pop_front();

  std::int64_t estimate_ns = host_receive_ns;
  if (window_.size() >= 2) {
    // Least squares on values relative to the window's first sample, so doubles keep ns precision.
    const Arrival& first = window_.front();
    double sn = 0, sa = 0, snn = 0, sna = 0;
    for (const auto& a : window_) {
      const double n = static_cast<double>(a.index - first.index);
      const double t = static_cast<double>(a.host_ns - first.host_ns);
      sn += n;
      sa += t;
      snn += n * n;
      sna += n * t;
    }
    const double count = static_cast<double>(window_.size());
    const double denominator = count * snn - sn * sn;
    if (denominator > 0) period_ns_ = std::max(0.0, (count * sna - sn * sa) / denominator);
    double offset = std::numeric_limits<double>::infinity();
    for (const auto& a : window_)
      offset = std::min(offset, static_cast<double>(a.host_ns - first.host_ns) -
                                    period_ns_ * static_cast<double>(a.index - first.index));
    const double last_n = static_cast<double>(window_.back().index - first.index);
    estimate_ns = first.host_ns + std::llround(offset + period_ns_ * last_n);
    estimate_ns = std::min(estimate_ns, host_receive_ns);
  }
  if (has_output_) estimate_ns = std::max(estimate_ns, last_out_ns_ + 1);
  has_output_ = true;
  last_out_ns_ = estimate_ns;
  return estimate_ns;
}

}  // namespace imud::drivers
