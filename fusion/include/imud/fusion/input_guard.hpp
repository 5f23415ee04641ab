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
//   reading at its rail     clipped (saturation_detector.hpp: the configured range, or the rail
//                           learnt from readings pinned at the largest value an axis has shown): a
//                           clipped gyro is integrated as measured (a lower bound of the rate, the
//                           best there is), its axes are passed on so the filter can catch up after
//                           it; a clipped accelerometer or magnetometer is not used for correction.
//                           kStatusSaturated either way.
//   reading == previous     held: a reading equal, bit for bit on all three axes, to the previous
//                           reading of that sensor is no new reading (a slower sensor written out at
//                           the row rate). Held accelerometer and magnetometer readings (of a sensor
//                           that repeats on at least half its rows, kSlowSensorRepeatFraction) are
//                           treated as absent; a held gyro is passed on as held, so the filter integrates
//                           the next new reading over the real time since the last one. Counted.
//                           A repeat that lasts kMaxHold_s is taken as a new reading of the same
//                           value: a sensor that still repeats then reads a constant (an ideal or
//                           a stuck sensor, a device at rest), and its readings must still count.

#include "imud/fusion/imu_sample.hpp"
#include "imud/fusion/saturation_detector.hpp"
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

/// A reading repeated bit for bit is held (no new reading) for at most this long [s]: longer than the
/// hold of any sensor slower than its stream that is still worth fusing (a 10 Hz magnetometer in
/// 100 Hz rows holds for 0.1 s; the held-out logger's 25 Hz accelerometer for 40 ms).
inline constexpr double kMaxHold_s = 0.25;
/// An accelerometer or magnetometer is slower than its rows, and its repeats are held, when it
/// repeats on at least this fraction of the last kRepeatWindow rows (half: a sensor at half the row
/// rate or slower). A sensor as fast as its rows repeats only now and then, and those readings are
/// real: on BROAD's phone-vibration trial the accelerometer repeats on 1 % of the rows, pinned at its
/// range, and dropping them from the tilt low-pass biased it (inclination 0.40° → 0.68°); BROAD's
/// magnetometer repeats on 29 %. The gyro's repeats are always held (its integration is exact
/// either way: the next new reading covers the time).
inline constexpr double kSlowSensorRepeatFraction = 0.5;
inline constexpr int kRepeatWindow = 64;
/// A step is a gap when it is longer than this many nominal intervals…
inline constexpr int kGapIntervals = 5;
/// …and longer than this [s]. A shorter one is a long step (rows lost, or a logger that paused):
/// it is integrated with the mean of the rates read at its two ends, and the readings after it
/// stand for one nominal interval, not for the time lost (GuardVerdict::long_step). Rows lost
/// for 0.1–0.2 s every 5 s of the simulated swinging wobble (a held-out logger's gaps reach
/// 0.19 s): layered 9D 40.8° with them as gaps (the rotation in them never integrated), 11.3°
/// integrated with the rate at their end as one reading's interval, 2.4° as now (clean 0.67°).
/// A gap's restart of the filters' fast start-up phase would do more harm than such a step.
inline constexpr double kMinGap_s = 0.25;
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
  /// Sensor full-scale ranges; a component at it (within kStatedRangeSlack) or beyond counts as
  /// saturated. Off by default (the file formats do not carry the range; the rail is then learnt
  /// from the data); drivers that know it set it.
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
  /// The step is longer than kGapIntervals nominal intervals but no gap (kMinGap_s): rows were
  /// lost. Its rate is bridged from the last reading to this one; this row's readings stand for
  /// reading_dt_s.
  bool long_step = false;
  double reading_dt_s = 0.0;  // the interval this row's readings stand for: dt_s, or the nominal one on a long step
  bool gyro_saturated = false;
  unsigned gyro_clipped_axes = 0;  // bit i: gyro axis i at its rail
  bool any_saturated = false;  // gyro, accelerometer or magnetometer at its range
  bool gyro_held = false;      // the gyro repeats its previous reading bit for bit
  bool accel_held = false;     // the same for the accelerometer (then not usable)
  bool mag_held = false;
  bool accel_usable = false;  // present, finite, not saturated
  bool mag_usable = false;
};

class InputGuard {
 public:
  /// Whether a sample is taken at all, and if not why: only the gyro and the time decide (a bad
  /// accelerometer or magnetometer reading is left out of a sample that is still taken).
  enum class Admission { kAccepted, kNonfiniteGyro, kImplausibleGyro, kDuplicateTime, kBackwardTime };
  /// The rule check() applies, after the sample last accepted at `last_timestamp_ns` (none: the
  /// first); the offline smoother asks it of a whole recording before its passes.
  static Admission admission(const ImuSample& sample, std::optional<std::int64_t> last_timestamp_ns);

  /// Throws std::invalid_argument for a gap_threshold_s outside its range.
  explicit InputGuard(const InputGuardParams& params = {});
  /// Judges a sample (already remapped) and updates the counters.
  GuardVerdict check(const ImuSample& sample, TrackerCounters& counters);
  std::optional<std::int64_t> last_timestamp_ns() const { return last_timestamp_ns_; }
  /// Steps longer than this are gaps now [ns].
  std::int64_t gap_threshold_ns() const;
  const NominalInterval& nominal_interval() const { return nominal_; }

 private:
  /// Held (a repeat of `previous`) or new; a new reading becomes `previous`.
  struct LastReading {
    std::optional<Eigen::Vector3d> value;
    std::int64_t timestamp_ns = 0;  // of the reading taken as new
    double repeat_fraction = 0.0;   // of the last `rows` readings that repeated their previous one
    int rows = 0;
  };
  /// The reading repeats the previous one bit for bit (within kMaxHold_s); a new one becomes
  /// `previous`.
  static bool repeats(const Eigen::Vector3d& reading, std::int64_t timestamp_ns, LastReading& previous);
  /// An accelerometer or magnetometer repeat is held when the sensor repeats on at least
  /// kSlowSensorRepeatFraction of its rows (it is slower than them).
  static bool held(const Eigen::Vector3d& reading, std::int64_t timestamp_ns, LastReading& previous);

  InputGuardParams params_;
  SaturationDetector gyro_clip_, accel_clip_, mag_clip_;
  LastReading previous_gyro_, previous_accel_, previous_mag_;
  unsigned gyro_clipped_axes_ = 0;  // of the last new gyro reading, for the rows that hold it
  std::optional<std::int64_t> fixed_gap_threshold_ns_;
  NominalInterval nominal_;
  std::optional<std::int64_t> last_timestamp_ns_;
};

}  // namespace imud::fusion
