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
//   |reading| ≥ range       saturated, when a range is configured: a saturated gyro is integrated as
//                           measured (the best rate there is) and flagged; a saturated accelerometer
//                           or magnetometer is not used for correction. kStatusSaturated either way.

#include "imud/fusion/imu_sample.hpp"
#include "imud/fusion/tracker_counters.hpp"

#include <cstdint>
#include <optional>

namespace imud::fusion {

// Readings beyond any MEMS sensor by orders of magnitude: a frame that claims more passed its
// checksum corrupted, or came from a driver bug; it is not motion. Integrating 1e30 rad/s would
// not even give NaN at once, just a meaningless orientation for as long as the filter takes to
// recover.
inline constexpr double kImplausibleGyroRadS = 1e3;    // 57,000 °/s; the fastest parts end at 4,000 °/s
inline constexpr double kImplausibleAccelMS2 = 1e4;    // 1,000 g; high-g parts end at 400 g
inline constexpr double kImplausibleMagUT = 1e5;       // 0.1 T; magnetometers saturate at a few mT

struct InputGuardParams {
  /// Steps longer than this are gaps [s]. Default 0.1 s (ten samples at 100 Hz, 40 at 400 Hz);
  /// range > 0. Set it above the longest normal interval of the device.
  double gap_threshold_s = 0.1;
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
  explicit InputGuard(const InputGuardParams& params = {});
  /// Judges a sample (already remapped) and updates the counters.
  GuardVerdict check(const ImuSample& sample, TrackerCounters& counters);
  std::optional<std::int64_t> last_timestamp_ns() const { return last_timestamp_ns_; }

 private:
  InputGuardParams params_;
  std::int64_t gap_threshold_ns_;
  std::optional<std::int64_t> last_timestamp_ns_;
};

}  // namespace imud::fusion
