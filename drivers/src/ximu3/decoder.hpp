#pragma once
// x-IMU3 (x-io Technologies): pure decoder of one message as the framer returns it (no LF; binary
// messages already unstuffed). docs/protocols.md:
//   ASCII  I,<µs>,gx,gy,gz,ax,ay,az (deg/s, g)   M,<µs>,x,y,z (a.u.)   Q,<µs>,w,x,y,z
//   binary 0x80 + letter, u64 µs, float32 arguments (0xC9 inertial, 0xCD magnetometer, 0xD1 quaternion)
// Other messages (A, JSON replies, …) are unsupported_message. The body frame is the device's.

#include "imud/drivers/decode_result.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <span>
#include <variant>

namespace imud::drivers::ximu3 {

struct Inertial {
  std::uint64_t timestamp_us = 0;
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();
};
struct Magnetometer {
  std::uint64_t timestamp_us = 0;
  Eigen::Vector3d field_au = Eigen::Vector3d::Zero();  // "arbitrary units": scale is an option downstream
};
struct Quaternion {
  std::uint64_t timestamp_us = 0;
  std::array<double, 4> wxyz{};  // the device's own estimate
};

using Message = std::variant<Inertial, Magnetometer, Quaternion>;

Decoded<Message> decode(std::span<const std::uint8_t> message);

}  // namespace imud::drivers::ximu3
