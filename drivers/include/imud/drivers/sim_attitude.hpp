#pragma once
// For the simulator's encoders of devices that send their own orientation (BNO08x RVC, VectorNav):
// the orientation a device would report, integrated from the samples' rates, starting from the tilt
// of the first sample's acceleration with yaw 0 (world ENU-like, body FLU).

#include "imud/fusion/imu_sample.hpp"

#include <Eigen/Core>

#include <optional>

namespace imud::drivers {

class SimAttitude {
 public:
  /// q_world_body (w, x, y, z) at this sample's time.
  Eigen::Vector4d update(const fusion::ImuSample& sample);

 private:
  std::optional<Eigen::Vector4d> q_wxyz_;
  std::int64_t last_ns_ = 0;
};

/// Intrinsic Z-Y-X angles (yaw, pitch, roll) of q_world_body (w, x, y, z), radians.
Eigen::Vector3d yaw_pitch_roll_rad(const Eigen::Vector4d& q_wxyz);

}  // namespace imud::drivers
