#include "imud/drivers/sim_attitude.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace imud::drivers {

Eigen::Vector4d SimAttitude::update(const fusion::ImuSample& sample) {
  Eigen::Quaterniond q;
  if (!q_wxyz_) {
    const Eigen::Vector3d a = sample.accel_m_s2.value_or(Eigen::Vector3d::UnitZ());
    const double roll = std::atan2(a.y(), a.z()), pitch = std::atan2(-a.x(), std::hypot(a.y(), a.z()));
    q = Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  } else {
    q = Eigen::Quaterniond((*q_wxyz_)[0], (*q_wxyz_)[1], (*q_wxyz_)[2], (*q_wxyz_)[3]);
    const Eigen::Vector3d rotation = sample.gyro_rad_s * (static_cast<double>(sample.timestamp_ns - last_ns_) * 1e-9);
    if (rotation.norm() > 0)
      q = (q * Eigen::Quaterniond(Eigen::AngleAxisd(rotation.norm(), rotation.normalized()))).normalized();
  }
  q_wxyz_ = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  last_ns_ = sample.timestamp_ns;
  return *q_wxyz_;
}

Eigen::Vector3d yaw_pitch_roll_rad(const Eigen::Vector4d& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)), std::asin(std::clamp(2 * (w * y - z * x), -1.0, 1.0)),
          std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))};
}

}  // namespace imud::drivers
