#pragma once
// Clipping of one sensor, axis by axis: a reading pinned at the end of its range.
//
// A sensor at full scale reports its rail, the same value (or one count off it, where the driver
// scales integers to floats) for as long as the motion exceeds it. Where the range is stated (a
// driver that knows the part's setting, the configuration's gyro_range_rad_s …), a component at
// it (within kStatedRangeSlack) is clipped. Where it is not, the rail is learnt from the data: on
// one axis and one sign, kPinnedReadings consecutive new readings within a count of each other, at
// the largest magnitude that axis has shown and beyond the smallest full scale any part of its kind
// offers (`floor`), are the rail; from then on a component within a count of it is clipped. A
// reading beyond a learnt rail shows it was a peak of the motion, not a rail: it is forgotten.
// A "count" is the resolution learnt from the data, the smallest non-zero step between consecutive
// readings of that axis, but at most kMaxCountFraction of the value (a float stream has no counts).
// Only new readings are fed (a held reading repeats bit for bit and says nothing new).

#include "imud/fusion/rotation.hpp"

#include <array>
#include <optional>

namespace imud::fusion {

/// A stated range is reached within this fraction: a ±2000 °/s part scaled at 16.4 LSB/(°/s)
/// ends at 32767 / 16.4 = 1998 °/s, 0.1 % short of its nominal range.
inline constexpr double kStatedRangeSlack = 0.005;
/// Consecutive new readings at one value that make a rail.
inline constexpr int kPinnedReadings = 4;
/// The most a count can be, relative to the value [1]: 12-bit converters step by 1/2048.
inline constexpr double kMaxCountFraction = 1e-3;
/// No rail below these: the smallest full scales on the market are ±125 °/s (gyro, 2.18 rad/s),
/// ±2 g (accelerometer) and ±88 µT (HMC5883L at 0.88 Ga); a device at rest repeats small values
/// that must never look like a rail.
inline constexpr double kGyroRailFloor_rad_s = 2.0;
inline constexpr double kAccelRailFloor_m_s2 = 18.0;
inline constexpr double kMagRailFloor_uT = 80.0;

class SaturationDetector {
 public:
  /// `stated_range`: the sensor's full scale when known (per axis, ±); `floor`: no rail below it.
  SaturationDetector(std::optional<double> stated_range, double floor);

  /// One new reading; returns the clipped axes as bits (1 << axis).
  unsigned update(const Vec3& reading);

  /// The learnt rail of `axis` on the positive (negative = false) or negative side, if any.
  std::optional<double> learnt_rail(int axis, bool positive) const;
  void reset();

 private:
  struct Side {
    double extreme = 0.0;                 // largest magnitude seen on this side
    double run_value = 0.0;               // the value the current run is pinned at
    int run = 0;                          // consecutive readings at run_value
    std::optional<double> rail;           // learnt
  };
  double count(int axis, double magnitude) const;

  std::optional<double> stated_range_;
  double floor_;
  std::array<Side, 6> sides_{};           // axis * 2 + (negative ? 1 : 0)
  std::array<double, 3> resolution_{};    // smallest non-zero step seen; 0 until one is
  Vec3 previous_ = Vec3::Zero();
  bool has_previous_ = false;
};

}  // namespace imud::fusion
