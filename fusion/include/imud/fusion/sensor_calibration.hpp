#pragma once
// The sensor calibration stage: the tracker's first step, in the sensor's own axes (before the
// mounting rotation). Both sensors follow one model, the one `imuctl calibrate` fits:
//   m_cal = S (m_raw − h)   magnetometer: h hard iron [µT], S soft iron (symmetric 3×3)
//   a_cal = M (a_raw − b)   accelerometer: b offset [m/s²], M scale and misalignment (3×3)
// The identity (h = b = 0, S = M = I) is the default and costs nothing.

#include "imud/fusion/imu_sample.hpp"
#include "imud/fusion/rotation.hpp"

namespace imud::fusion {

struct SensorCalibration {
  Vec3 mag_hard_iron_uT = Vec3::Zero();
  Mat3 mag_soft_iron = Mat3::Identity();
  Vec3 accel_offset_m_s2 = Vec3::Zero();
  Mat3 accel_matrix = Mat3::Identity();

  bool is_identity() const;
  /// Calibrates the sample's accelerometer and magnetometer in place (the gyro is untouched).
  void apply(ImuSample& sample) const;
};

}  // namespace imud::fusion
