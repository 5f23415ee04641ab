#include "imud/fusion/field_lag.hpp"

#include "imud/fusion/input_guard.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

namespace imud::fusion {

double estimate_field_lag_rows(std::span<const ImuSample> samples, std::span<const std::uint32_t> rows,
                            double max_lag_s) {
  const int h = kFieldLagHalfWindowRows;
  const auto n = static_cast<std::ptrdiff_t>(rows.size());
  if (n < 3 || !(max_lag_s >= 0.0)) return 0;
  const auto row = [&](std::ptrdiff_t j) -> const ImuSample& { return samples[rows[static_cast<std::size_t>(j)]]; };
  // The median row interval, from up to 1001 steps spread over the recording.
  std::vector<std::int64_t> steps;
  const std::ptrdiff_t stride = std::max<std::ptrdiff_t>(1, (n - 1) / 1000);
  for (std::ptrdiff_t j = 1; j < n; j += stride) steps.push_back(row(j).timestamp_ns - row(j - 1).timestamp_ns);
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
  const std::int64_t interval_ns = steps[steps.size() / 2];
  if (interval_ns <= 0) return 0;
  const std::int64_t gap_ns = kGapIntervals * interval_ns;
  const int max_lag_rows = static_cast<int>(std::floor(max_lag_s * 1e9 / static_cast<double>(interval_ns)));
  const std::ptrdiff_t margin = h + max_lag_rows + 1;
  if (n < 2 * margin + 1) return 0;

  // angle(j): ∫ω dt over rows 1 … j (a row's gyro reading is the mean over the interval that ends
  // at it); gaps(j): the steps up to row j longer than gap_ns. A window at row k reads them from
  // k − margin to k + margin only, so they are kept for the last 2 margin + 2 rows (a ring), worked
  // out as the windows move on: an hour at 1 kHz would otherwise hold 100 MB of them. The ring's
  // length is a power of two, so a slot is a mask, not a division.
  const std::size_t ring = std::bit_ceil(static_cast<std::size_t>(2 * margin + 2));
  std::vector<Vec3> angle_ring(ring, Vec3::Zero());
  std::vector<std::uint32_t> gaps_ring(ring, 0);
  std::ptrdiff_t worked_out = 0;  // angle and gaps are known up to this row
  const auto slot = [mask = ring - 1](std::ptrdiff_t j) { return static_cast<std::size_t>(j) & mask; };
  const auto work_out_to = [&](std::ptrdiff_t last) {
    for (; worked_out < last; ++worked_out) {
      const std::ptrdiff_t j = worked_out + 1;
      const std::int64_t dt_ns = row(j).timestamp_ns - row(j - 1).timestamp_ns;
      const bool gap = dt_ns <= 0 || dt_ns > gap_ns;
      angle_ring[slot(j)] = angle_ring[slot(j - 1)] + row(j).gyro_rad_s * (gap ? 0.0 : 1e-9 * static_cast<double>(dt_ns));
      gaps_ring[slot(j)] = gaps_ring[slot(j - 1)] + (gap ? 1u : 0u);
    }
  };
  const auto angle = [&](std::ptrdiff_t j) -> const Vec3& { return angle_ring[slot(j)]; };
  const auto gaps = [&](std::ptrdiff_t j) { return gaps_ring[slot(j)]; };
  const int shifts = 2 * max_lag_rows + 1;
  // Per shift, the sum and the sum of squares over the windows of its residual's difference from
  // lag 0's: a shift wins only where it is better than no shift beyond doubt.
  std::vector<double> sum(static_cast<std::size_t>(shifts), 0.0);
  std::vector<double> sum2(static_cast<std::size_t>(shifts), 0.0);
  std::vector<double> r(static_cast<std::size_t>(shifts), 0.0);
  std::size_t used = 0;
  std::size_t qualified = 0;
  const std::size_t window_stride =
      std::max(kFieldLagStride, static_cast<std::size_t>(n - 2 * margin) / kFieldLagMaxWindows);
  for (std::ptrdiff_t k = margin; k + margin < n; ++k) {
    work_out_to(k + margin);
    const ImuSample& before = row(k - h);
    const ImuSample& here = row(k);
    const ImuSample& after = row(k + h);
    if (!before.mag_uT || !here.mag_uT || !after.mag_uT) continue;
    if (gaps(k + margin) != gaps(k - margin)) continue;
    // One window in window_stride of those that qualify: thousands are enough, and the search
    // stays a small part of the smoother's cost.
    if (qualified++ % window_stride != 0) continue;
    const Vec3 change = *after.mag_uT - *before.mag_uT;
    for (int s = 0; s < shifts; ++s) {
      const int lag = s - max_lag_rows;
      // Readings are means over their row's interval, so they stand for its middle: the field
      // turned from the middle of row k − h to the middle of row k + h (shifted by the lag).
      const Vec3 turn = 0.5 * (angle(k + h - lag) + angle(k + h - lag - 1) - angle(k - h - lag) - angle(k - h - lag - 1));
      r[static_cast<std::size_t>(s)] = (change + turn.cross(*here.mag_uT)).squaredNorm();
    }
    // A reading that is not finite (the tracker drops or ignores it) would poison every sum.
    bool finite = true;
    for (const double v : r) finite = finite && std::isfinite(v);
    if (!finite) continue;
    const double r0 = r[static_cast<std::size_t>(max_lag_rows)];
    for (std::size_t s = 0; s < r.size(); ++s) {
      const double d = r[s] - r0;
      sum[s] += d;
      sum2[s] += d * d;
    }
    ++used;
  }
  if (used < 2) return 0;
  // The shift with the lowest residual, if its mean difference from lag 0 is below zero by more
  // than kFieldLagSignificance standard errors; else 0 (a constant turn, or too little rotation,
  // cannot tell a late field from a turned one).
  const double count = static_cast<double>(used);
  int best = max_lag_rows;
  for (int s = 0; s < shifts; ++s) {
    const auto i = static_cast<std::size_t>(s);
    const double mean = sum[i] / count;
    const double variance = std::max(0.0, (sum2[i] - count * mean * mean) / (count - 1.0));
    const bool significant = mean < 0.0 && mean * mean * count > kFieldLagSignificance * kFieldLagSignificance * variance;
    if (significant && sum[i] < sum[static_cast<std::size_t>(best)]) best = s;
  }
  if (best == max_lag_rows) return 0.0;
  // Between rows: the vertex of the parabola through the best shift and its neighbours.
  double fraction = 0.0;
  if (best > 0 && best + 1 < shifts) {
    const double below = sum[static_cast<std::size_t>(best - 1)];
    const double at = sum[static_cast<std::size_t>(best)];
    const double above = sum[static_cast<std::size_t>(best + 1)];
    const double curvature = below - 2.0 * at + above;
    if (curvature > 0.0) fraction = std::clamp(0.5 * (below - above) / curvature, -0.5, 0.5);
  }
  return best - max_lag_rows + fraction;
}

}  // namespace imud::fusion
