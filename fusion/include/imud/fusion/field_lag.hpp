#pragma once
// How far a recording's magnetometer lags its gyro, measured from the recording itself.
//
// A field fixed in the world turns in the body at −ω: over a short window, the change between two
// field readings is m(k+h) − m(k−h) ≈ −(∫ω dt) × m(k), with ∫ω over the gyro rows the field
// changed in. When the field readings are measured `lag` rows before the rows that carry them (a
// magnetometer with a slower internal filter or a later read-out than the gyro), that change happened
// over the gyro rows k−h+1−lag … k+h−lag. The lag is the shift that makes the two agree best
// (least squares over the recording). Rest rows add the same to every shift; rotation decides.
//
// Why it matters: a heading layer that reads the field at the wrong time sees it turned by ω·lag,
// and under a steady turn that is a heading error with a mean (BROAD trial 30, turning about the
// vertical at about −1 rad/s: the field rotated by the optical reference's orientation at the same
// row is 6.7° off its rest azimuth on average in motion; against the reference 10 ms earlier −2.6°,
// 20 ms earlier +1.8°; this measure says 14 ms). The offline smoother (offline_smoother.hpp) has
// every reading at hand and moves each one to the row it was measured at.

#include "imud/fusion/imu_sample.hpp"

#include <cstddef>
#include <cstdint>
#include <span>

namespace imud::fusion {

/// Rows either side of the reading in the field change (the window is 2 h rows long).
inline constexpr int kFieldLagHalfWindowRows = 2;
/// One window in this many is summed (on BROAD's 50,000 rows, 12,000 windows) …
inline constexpr std::size_t kFieldLagStride = 4;
/// … or in more, so that at most about this many are (the stride counts rows, so fewer where the
/// field is not on every row): a longer recording does not measure its lag better for more windows
/// (the lag is the device's), and an hour at 1 kHz would otherwise spend 75 ns a row here, a fifth
/// of the smoother's cost.
inline constexpr std::size_t kFieldLagMaxWindows = 12'000;
/// A shift is taken only where its residual is below lag 0's by more than this many standard
/// errors of the mean difference over the windows (the usual three-sigma test): noise alone picks a
/// shift at random where the motion cannot tell (a constant turn, a still body).
inline constexpr double kFieldLagSignificance = 3.0;

/// The lag of the field readings behind the gyro, in rows (positive: the field reading on a row was
/// measured `lag` rows earlier; between rows from the parabola through the best shift and its
/// neighbours), over the rows samples[rows[0]], samples[rows[1]], … (in time order,
/// as the tracker accepts them), searched within ±max_lag_s (in rows of the median row interval).
/// A window across a step longer than kGapIntervals median intervals is skipped. 0 when no row has
/// what the measure needs (field readings on rows k − h, k and k + h), or no shift is better than
/// none beyond doubt (kFieldLagSignificance).
double estimate_field_lag_rows(std::span<const ImuSample> samples, std::span<const std::uint32_t> rows,
                            double max_lag_s);

}  // namespace imud::fusion
