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
// decode() also takes binary output packets (0xFA …, vectornav/binary.hpp) into the same Message:
// a device may send both in one stream.

#include "imud/drivers/decode_result.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace imud::drivers::vectornav {

inline constexpr std::size_t kMaxLine = 256;
/// The field arrives in gauss, ASCII and binary alike (UM001): 1 G = 100 µT.
inline constexpr double kUtPerGauss = 100.0;

struct Message {
  std::string_view header;  // "VNYMR", "VNIMU" or "binary"
  std::optional<Eigen::Vector3d> gyro_rad_s;              // FLU
  std::optional<Eigen::Vector3d> accel_m_s2;              // FLU, specific force
  std::optional<Eigen::Vector3d> mag_uT;                  // FLU
  std::optional<Eigen::Vector4d> device_q_enu_flu_wxyz;   // the device's attitude, as ENU/FLU
  std::optional<std::uint64_t> time_startup_ns;           // binary TimeStartup: the device's clock
  /// Binary fields present but not read, as (group − 1) << 8 | bit.
  std::vector<std::uint16_t> skipped_fields;
};

std::uint8_t xor8(std::string_view covered);
/// CRC-16-CCITT, initial value 0: the ASCII lines' 4-digit checksum and the binary packets' CRC
/// (UM001 §4.3.5) are the same function.
std::uint16_t crc16(std::span<const std::uint8_t> covered);
std::uint16_t crc16(std::string_view covered);

/// q_enu_flu (w, x, y, z) of the manual's yaw, pitch, roll: a 3-2-1 sequence from NED to the body
/// (yaw about down, pitch about right, roll about forward), q_ned_frd = Rz·Ry·Rx.
Eigen::Vector4d enu_flu_from_ypr_deg(double yaw_deg, double pitch_deg, double roll_deg);

/// The line's checksum (either kind) matches.
bool checksum_ok(std::string_view line);
/// `frame` as the framer returns it: a line from '$' up to (not including) CR LF, or a binary packet.
Decoded<Message> decode(std::span<const std::uint8_t> frame);
std::string describe_frame(std::span<const std::uint8_t> line);

}  // namespace imud::drivers::vectornav
