#pragma once
// The measurement and estimate types that flow between drivers, fusion and publishers.

#include <Eigen/Core>

#include <cstdint>
#include <optional>

namespace imud::fusion {

/// One IMU measurement in the device's body frame, in SI units.
struct ImuSample {
  /// Device time where the protocol has one (unwrapped), else the host receive time; ns.
  std::int64_t timestamp_ns = 0;
  /// steady_clock time when the bytes arrived on the host; 0 for files and the simulator.
  std::int64_t host_receive_ns = 0;
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> accel_m_s2;  // specific force, body frame
  std::optional<Eigen::Vector3d> mag_uT;      // magnetic flux density, body frame
  /// The device's own orientation estimate, where its protocol sends one (w, x, y, z; the world
  /// frame is the device's: see docs/protocols.md per device). Carried beside imud's, never fused.
  std::optional<Eigen::Vector4d> device_q_world_body_wxyz;
};

/// Standard gravity (m/s²); the world frame is ENU with gravity along −z (ROS REP 103).
inline constexpr double kStandardGravity_m_s2 = 9.80665;

}  // namespace imud::fusion
