// HostTimeSmoother on synthetic USB-like arrivals: samples measured every 5 ms, delivered in bursts.

#include "imud/drivers/host_time_smoother.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace imud::drivers {
namespace {

constexpr std::int64_t kPeriodNs = 5'000'000;  // 200 Hz
constexpr std::int64_t kStartNs = 1'000'000'000'000;

/// Sample n measured at kStartNs + n·T; the host sees it at the next burst boundary (every
/// `burst_ns`) plus a random scheduling delay of up to 2 ms.
std::vector<std::int64_t> bursty_arrivals(int count, std::int64_t burst_ns, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::int64_t> delay(0, 2'000'000);
  std::vector<std::int64_t> out;
  std::int64_t last = 0;
  std::int64_t burst_delay = delay(rng);
  for (int n = 0; n < count; ++n) {
    const std::int64_t measured = kStartNs + n * kPeriodNs;
    const std::int64_t boundary = (measured / burst_ns + 1) * burst_ns;
    if (boundary != last) burst_delay = delay(rng);
    last = boundary;
    out.push_back(boundary + burst_delay);
  }
  return out;
}

TEST(HostTimeSmoother, RemovesBurstJitterAndRecoversThePeriod) {
  const auto arrivals = bursty_arrivals(4000, 16'000'000, 7);  // 16 ms USB bursts, ~3 samples each
  HostTimeSmoother smoother;
  double raw_jitter = 0, smoothed_jitter = 0;
  std::int64_t max_ahead_ns = 0;
  std::int64_t previous = 0;
  for (std::size_t n = 0; n < arrivals.size(); ++n) {
    const std::int64_t t = smoother.smooth_ns(arrivals[n]);
    if (n > 0) {
      ASSERT_GT(t, previous) << n;  // strictly increasing
    }
    max_ahead_ns = std::max(max_ahead_ns, t - arrivals[n]);
    if (n >= 1000) {  // after the window has filled
      const double dt_smoothed = static_cast<double>(t - previous) - kPeriodNs;
      const double dt_raw = static_cast<double>(arrivals[n] - arrivals[n - 1]) - kPeriodNs;
      smoothed_jitter = std::max(smoothed_jitter, std::abs(dt_smoothed));
      raw_jitter = std::max(raw_jitter, std::abs(dt_raw));
    }
    previous = t;
  }
  EXPECT_NEAR(smoother.period_ns(), kPeriodNs, kPeriodNs * 0.002);
  EXPECT_GT(raw_jitter, 4e6);          // the input really is bursty
  // Measured: raw steps deviate from the period by up to ~11 ms, smoothed ones by ~0.26 ms.
  EXPECT_LT(smoothed_jitter, 0.5e6);
  EXPECT_LE(max_ahead_ns, 10);  // only the 1 ns steps that keep a caught-up output increasing
}

TEST(HostTimeSmoother, SameArrivalTimeStillMovesForward) {
  HostTimeSmoother smoother;
  const std::int64_t a = smoother.smooth_ns(100);
  const std::int64_t b = smoother.smooth_ns(100);
  const std::int64_t c = smoother.smooth_ns(100);
  EXPECT_LT(a, b);
  EXPECT_LT(b, c);
}

TEST(HostTimeSmoother, LongGapStartsANewFit) {
  HostTimeSmoother smoother;
  for (int n = 0; n < 100; ++n) smoother.smooth_ns(kStartNs + n * kPeriodNs);
  const std::int64_t after_gap = kStartNs + 100 * kPeriodNs + 3'000'000'000;
  EXPECT_EQ(smoother.smooth_ns(after_gap), after_gap);  // not extrapolated from the old fit
  EXPECT_EQ(smoother.smooth_ns(after_gap + 2'000'000), after_gap + 2'000'000);
}

}  // namespace
}  // namespace imud::drivers
