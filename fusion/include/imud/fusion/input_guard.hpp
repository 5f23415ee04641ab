#pragma once
// The rules for input that must not reach the filter state. One stage, first in the signal path
// after the axis remap; it decides, the tracker counts and flags.
//
//   gyro NaN/Inf            sample dropped (no estimate): without a rate nothing can be propagated.
//   gyro implausible        the same, for a rate beyond any sensor (kImplausibleGyroRadS).
//   accel or mag NaN/Inf    that reading is treated as absent for this sample; the sample is kept.
//   accel or mag implausible  the same, beyond any sensor (kImplausibleAccelMS2, kImplausibleMagUT).
//   timestamp == last       dropped as a duplicate (a repeated packet).
//   timestamp <  last       dropped as backward (reordered or a clock reset); the last accepted time
//                           stays the reference, so a burst of old samples cannot rewind the state.
//   step > gap threshold    a gap: the sample is accepted, but the interval before it is not
//                           integrated (nothing is known about the motion in it). The orientation is
//                           held, the integrator forgets its previous rate, the estimate carries
//                           kStatusGap, and the correction filter restarts its fast start-up phase so
//                           that gravity (and the magnetometer) pull it back quickly.
//                           The threshold is learnt from the stream (NominalInterval below): a step
//                           longer than kGapIntervals nominal intervals (four samples lost in a
//                           row) and longer than kMinGap_s, so a 4 Hz telemetry stream integrates its
//                           0.25 s steps while a 1 kHz USB IMU still rides out a 50 ms stall. A
//                           configured gap_threshold_s replaces the learnt threshold.
//   |reading| ≥ range       saturated, when a range is configured: a saturated gyro is integrated as
//                           measured (the best rate there is) and flagged; a saturated accelerometer
//                           or magnetometer is not used for correction. kStatusSaturated either way.

#include "imud/fusion/imu_sample.hpp"
#include "imud/fusion/tracker_counters.hpp"

#include <cstdint>
#include <optional>
#include <string>

namespace imud::fusion {

// Readings beyond any MEMS sensor by orders of magnitude: a frame that claims more passed its
// checksum corrupted, or came from a driver bug; it is not motion. Integrating 1e30 rad/s would
// not even give NaN at once, just a meaningless orientation for as long as the filter takes to
// recover.
inline constexpr double kImplausibleGyroRadS = 1e3;    // 57,000 °/s; the fastest parts end at 4,000 °/s
inline constexpr double kImplausibleAccelMS2 = 1e4;    // 1,000 g; high-g parts end at 400 g
inline constexpr double kImplausibleMagUT = 1e5;       // 0.1 T; magnetometers saturate at a few mT

/// A step is a gap when it is longer than this many nominal intervals…
inline constexpr int kGapIntervals = 5;
/// …and longer than this [s]: a stretch this short is integrated with the rate at its end, as the
/// motion in it is still that rate (and a gap's restart of the filters' fast start-up phase would
/// do more harm than the step).
inline constexpr double kMinGap_s = 0.1;
/// Before the stream has shown a step, a first step longer than this is a gap [s].
inline constexpr double kFirstStepGap_s = 1.0;
/// Range of a configured gap threshold [s]: (0, kMaxGapThreshold_s]. Above an hour no threshold
/// means anything for an IMU, and nanoseconds of it must fit in int64 (1e10 s did not).
inline constexpr double kMaxGapThreshold_s = 3600.0;

/// Why `gap_threshold_s` is not a valid gap threshold ("1e+10 is outside (0, 3600] s"), nullopt when
/// it is.
std::optional<std::string> gap_threshold_error(double gap_threshold_s);

/// The stream's nominal sample interval, learnt from its timestamps: the median of the last
/// kWindow steps (robust to jitter, to lost samples and to the gaps themselves), recomputed once
/// per kWindow steps once the window is full, so it costs a few ns per sample.
class NominalInterval {
 public:
  static constexpr int kWindow = 15;
  void add_step(std::int64_t step_ns);
  /// nullopt until the first step.
  std::optional<std::int64_t> interval_ns() const { return median_ns_; }

 private:
  std::int64_t steps_ns_[kWindow] = {};
  int count_ = 0;         // steps stored, up to kWindow
  int next_ = 0;          // ring position of the next step
  int since_median_ = 0;  // steps since the median was computed
  std::optional<std::int64_t> median_ns_;
};

struct InputGuardParams {
  /// Steps longer than this are gaps [s]; range (0, kMaxGapThreshold_s]. nullopt (default): learnt
  /// from the stream, kGapIntervals nominal intervals and at least kMinGap_s. Set it to override,
  /// above the longest normal interval of the device.
  std::optional<double> gap_threshold_s;
  /// Sensor full-scale ranges; a component at or beyond it counts as saturated. Off by default
  /// (the file formats do not carry the range); drivers that know it set it.
  std::optional<double> gyro_range_rad_s;
  std::optional<double> accel_range_m_s2;
  std::optional<double> mag_range_uT;
};

/// What the guard decided about one sample.
struct GuardVerdict {
  bool accepted = false;
  bool first = false;        // first accepted sample: nothing to integrate yet
  bool gap = false;          // the interval before it is not integrated
  double dt_s = 0.0;         // interval to integrate (0 when first or gap)
  bool gyro_saturated = false;
  bool any_saturated = false;  // gyro, accelerometer or magnetometer at its range
  bool accel_usable = false;  // present, finite, not saturated
  bool mag_usable = false;
};

class InputGuard {
 public:
  /// Throws std::invalid_argument for a gap_threshold_s outside its range.
  explicit InputGuard(const InputGuardParams& params = {});
  /// Judges a sample (already remapped) and updates the counters.
  GuardVerdict check(const ImuSample& sample, TrackerCounters& counters);
  std::optional<std::int64_t> last_timestamp_ns() const { return last_timestamp_ns_; }
  /// Steps longer than this are gaps now [ns].
  std::int64_t gap_threshold_ns() const;
  const NominalInterval& nominal_interval() const { return nominal_; }

 private:
  InputGuardParams params_;
  std::optional<std::int64_t> fixed_gap_threshold_ns_;
  NominalInterval nominal_;
  std::optional<std::int64_t> last_timestamp_ns_;
};

}  // namespace imud::fusion
