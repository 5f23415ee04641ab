#pragma once
// Offline smoothing: the orientation at every sample of a whole recording, estimated from the
// samples before and after it.
//
// Two passes of the tracker (the same stages and filter as online), then one combination:
//  0. The field readings move to the rows they were measured at: the magnetometer's lag behind the
//     gyro is measured from the recording (field_lag.hpp). A late field is a heading error with a
//     mean while the body turns one way, the same in both passes, so the combination cannot cancel
//     it (BROAD, 14 ms late: trial 30 offline 4.67° total without this, 1.61° with it).
//  1. Forward: the tracker as online, over every sample (its counters are the result's).
//  2. Backward: the accepted samples in reverse (time mirrored, gyro negated; for interval-mean
//     samples each reading moves to the sample that starts its interval, so it is again the mean
//     over the interval that ends there), starting from the forward pass's orientation, gyro bias
//     and magnetic field reference at the end: converged from its first sample and in the same
//     heading frame, which matters in 6D.
//  2b. Where one pass's detector called field readings disturbed and the other's did not, both
//     passes run again, each without the readings the other called disturbed (a detector trips
//     late on the way into a disturbance; the other pass, coming out of it, still holds the field
//     off there). Costs a second pair of passes when it runs.
//  3. Per sample the two orientations are combined in the world frame, tilt (rotation about
//     horizontal axes) and heading (about the vertical) each weighted by the inverse of its pass's
//     variance: q = exp(w ∘ log(q_b ⊗ q_f⁻¹)) ⊗ q_f, w = P_f / (P_f + P_b) per axis group.
//
// The variance of each pass is a scalar per layer, in units of that layer's steady-state variance,
// from the filter's time constant τ (accel_tau_s for tilt, mag_tau_s for heading): while the layer
// corrects, dP/dt = (2/τ)(1 − P); while it cannot (accelerometer rejected or missing; field
// disturbed in either pass, missing or silent for kMagSilence_s), dP/dt = 2/τ, the same drift
// without the correction. Each pass starts at initial_variance (the backward pass too: it takes the
// forward pass's orientation and bias, but its low-passes start empty) and is set back to it after
// a gap. This is what decides, with both sides known, how long a magnetic disturbance or an accelerometer outage lasts
// and which side of it to trust: the pass that comes out of clean data is weighted, the one that
// rode the disturbance on its gyro is not. Kinetic accelerations, the low-passes' lag and
// the bias's slow drift come out of the two passes with opposite signs and cancel in the mean.
//
// Memory: both passes' results, about 100 bytes per accepted sample, beside the caller's samples
// (an hour at 1 kHz: 350 MB, and the caller's samples 520 MB).
// Time: the lag measure, two tracker passes (four when step 2b runs) and one log and exp per
// sample, linear in the recording's length.

#include "imud/fusion/estimate.hpp"
#include "imud/fusion/imu_sample.hpp"
#include "imud/fusion/tracker.hpp"
#include "imud/fusion/tracker_counters.hpp"

#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace imud::fusion {

struct OfflineParams {
  /// Stages and filter of both passes (filter, layered settings, remap, rest, gaps, ranges).
  /// initial_q_world_body is not used: the forward pass starts from the backward pass's estimate.
  /// layered.output_lead_s is applied once, to the combined orientation.
  TrackerConfig tracker;
  /// Variance of a pass at its cold start and after a gap, in units of the steady-state variance
  /// of each layer [1]; default 100 (a start from one accelerometer and field reading, before the
  /// bias is known, is off by about ten times the steady-state error); range >= 1.
  double initial_variance = 100.0;
  /// The field readings are moved to the rows they were measured at: their lag behind the gyro is
  /// measured from the recording (field_lag.hpp) within ±max_field_lag_s [s]; default 0.05 (a
  /// magnetometer's filter delay is milliseconds to tens of them); range [0, kMaxFieldLag_s]
  /// (0: not moved).
  double max_field_lag_s = 0.05;
};

/// The largest max_field_lag_s [s].
inline constexpr double kMaxFieldLag_s = 0.5;

/// The settings' error ("initial_variance must be >= 1", "max_field_lag_s must be in …", the tracker's), or nullopt when valid.
std::optional<std::string> offline_params_error(const OfflineParams& params);

/// Smooths `samples` (in the order recorded, as the online tracker reads them) and hands `sink`
/// one estimate per sample the tracker accepts, in time order, with the forward pass's rate, bias
/// and status. Returns the forward pass's counters (what was dropped and why). Throws
/// std::invalid_argument for invalid params.
/// `sink` gets each estimate with the position in `samples` of the sample it is for.
using OfflineSink = std::function<void(std::size_t sample_index, const Estimate&)>;
TrackerCounters smooth_offline(std::span<const ImuSample> samples, const OfflineParams& params,
                               const OfflineSink& sink);

/// The same, collected.
std::vector<Estimate> smooth_offline(std::span<const ImuSample> samples, const OfflineParams& params,
                                     TrackerCounters* counters = nullptr);

}  // namespace imud::fusion
