#pragma once
// VectorNav VN-100/200/300 ASCII output: pure decoder of one line as the framer returns it (from
// '$' to before CR LF). VN-100 User Manual UM001 (docs/protocols.md):
//   $VNYMR,yaw,pitch,roll,magX,magY,magZ,accX,accY,accZ,gyroX,gyroY,gyroZ*CS   (register 27)
//   $VNIMU,magX,magY,magZ,accX,accY,accZ,gyroX,gyroY,gyroZ,temp,pressure*CS  (register 54)
// CS: two hex digits, the XOR of the bytes between '$' and '*', or four hex digits, CRC-16-CCITT
// (XMODEM: poly 0x1021, init 0) over the same bytes. A device set to send no checksum ("XX") is
// not read: nothing would tell its lines from noise. Degrees, gauss, m/s², rad/s in the sensor's frame,
// x forward, y right, z down (the manual's body frame, NED world): converted here to FLU, µT and
// rad exactly once. Other $VN… lines (register replies, other async outputs) are unsupported.

#include "imud/drivers/decode_result.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace imud::drivers::vectornav {

inline constexpr std::size_t kMaxLine = 256;

struct Message {
  std::string_view header;  // "VNYMR" or "VNIMU"
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();   // FLU
  Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();   // FLU, specific force
  Eigen::Vector3d mag_uT = Eigen::Vector3d::Zero();       // FLU
  std::optional<Eigen::Vector4d> device_q_enu_flu_wxyz;   // VNYMR's yaw, pitch, roll, as ENU/FLU
};

std::uint8_t xor8(std::string_view covered);
std::uint16_t crc16(std::string_view covered);

/// The line's checksum (either kind) matches.
bool checksum_ok(std::string_view line);
/// `line` from '$' up to (not including) CR LF.
Decoded<Message> decode(std::span<const std::uint8_t> line);
std::string describe_frame(std::span<const std::uint8_t> line);

}  // namespace imud::drivers::vectornav
