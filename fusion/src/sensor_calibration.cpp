#include "imud/fusion/sensor_calibration.hpp"

namespace imud::fusion {

bool SensorCalibration::is_identity() const {
  return mag_hard_iron_uT.isZero(0.0) && mag_soft_iron == Mat3::Identity() && accel_offset_m_s2.isZero(0.0) &&
         accel_matrix == Mat3::Identity();
}

void SensorCalibration::apply(ImuSample& sample) const {
  if (sample.mag_uT) sample.mag_uT = mag_soft_iron * (*sample.mag_uT - mag_hard_iron_uT);
  if (sample.accel_m_s2) sample.accel_m_s2 = accel_matrix * (*sample.accel_m_s2 - accel_offset_m_s2);
}

}  // namespace imud::fusion
