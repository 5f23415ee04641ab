#pragma once
// WitMotion: pure decoder of one frame of either family. Raw int16 words become SI exactly here,
// with the device's configured ranges.
//   standard (WT901, JY901, HWT901B; TTL, RS-232, USB serial): 11 bytes 0x55, TYPE 0x50…0x5F, four
//     int16 words, SUM (low byte of the sum of bytes 0…9).
//   Bluetooth family (WT901BLECL and other BLE 5.0 models, also on their USB cable): 20 bytes
//     without a checksum (vendor datasheet WT901BLECL §6.1):
//     0x55 0x61, then acceleration x, y, z, angular velocity x, y, z, angle x, y, z (nine int16, the
//       standard protocol's scales): one whole sample, sent by default;
//     0x55 0x71, the first register number (u16), then eight int16 registers from it: the reply to
//       a read request FF AA 27 REG 00. Magnetic field (registers 0x3A…0x3C, unit mG: 0.1 µT) and
//       the quaternion (0x51…0x54, /32768, scalar first: a capture's quaternion matches its yaw so)
//       are decoded; other replies (time 0x30…, temperature 0x40, …) are unsupported_message.

#include "imud/drivers/decode_result.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <variant>

namespace imud::drivers::witmotion {

inline constexpr std::size_t kFrameSize = 11;
inline constexpr std::size_t kBleFrameSize = 20;
inline constexpr std::uint8_t kBleCombined = 0x61;
inline constexpr std::uint8_t kBleRegisters = 0x71;
/// µT per count of the Bluetooth family's magnetometer registers (the vendor's unit is mG).
inline constexpr double kBleMag_uT_per_count = 0.1;
inline constexpr std::uint8_t kStartByte = 0x55;

enum class FrameType : std::uint8_t {
  chip_time = 0x50,
  accel = 0x51,
  gyro = 0x52,
  angle = 0x53,
  mag = 0x54,
  quaternion = 0x59,
};

/// Which of the four 0x59 words is the scalar: the vendor does not say (docs/protocols.md). Its SDK names
/// them q0…q3, the usual scalar-first naming, so that is the default; a third-party library
/// documents X, Y, Z, W.
enum class QuaternionOrder { wxyz, xyzw };

struct DecodeOptions {
  double accel_range_g = 16.0;        // register 0x21 on the device
  double gyro_range_deg_s = 2000.0;   // register 0x20 on the device
  QuaternionOrder quaternion_order = QuaternionOrder::wxyz;
  /// µT per magnetometer count. The standard protocol's SDK gives no scale, so its magnetometer
  /// frames only become µT when this is set; otherwise the raw counts are decoded and the sample
  /// has no mag. The Bluetooth family's registers are in mG: kBleMag_uT_per_count unless set.
  std::optional<double> mag_uT_per_count;
};

struct ChipTime {
  int year = 0;  // 2000 + YY
  int month = 0, day = 0, hour = 0, minute = 0, second = 0, millisecond = 0;
};
struct Accel {
  Eigen::Vector3d accel_m_s2;
  double temperature_c = 0.0;
};
struct Gyro {
  Eigen::Vector3d gyro_rad_s;
};
struct Angle {
  Eigen::Vector3d roll_pitch_yaw_rad;  // Z-Y-X order, the device's own estimate
};
struct Mag {
  std::array<std::int16_t, 3> raw_counts{};
  std::optional<Eigen::Vector3d> mag_uT;
  bool register_reply = false;  // Bluetooth family: a reply to a read, not part of a frame group
};
struct Quaternion {
  std::array<double, 4> wxyz{};  // the device's own orientation estimate, scalar first
};
/// Bluetooth family 0x61: a whole sample in one packet.
struct Combined {
  Eigen::Vector3d accel_m_s2;
  Eigen::Vector3d gyro_rad_s;
  Eigen::Vector3d roll_pitch_yaw_rad;
};

using Message = std::variant<ChipTime, Accel, Gyro, Angle, Mag, Quaternion, Combined>;

/// Bytes a frame starting with 0x55, `type` has: kFrameSize, kBleFrameSize, or 0 for a type that
/// starts no frame.
constexpr std::size_t frame_size(std::uint8_t type) {
  if (type >= 0x50 && type <= 0x5F) return kFrameSize;
  if (type == kBleCombined || type == kBleRegisters) return kBleFrameSize;
  return 0;
}

/// One frame of exactly frame_size() bytes: start byte, size, checksum (standard family), then the
/// type. Unknown types (e.g. 0x55 port status, 0x56 pressure) are unsupported_message.
Decoded<Message> decode(std::span<const std::uint8_t> frame, const DecodeOptions& options = {});

/// What a valid frame is, for saying which frames a stream holds: "WitMotion 0x56",
/// "WitMotion BLE register reply 0x30".
std::string describe_frame(std::span<const std::uint8_t> frame);

/// Low byte of the sum of the first 10 bytes.
std::uint8_t checksum(std::span<const std::uint8_t> first_ten);

}  // namespace imud::drivers::witmotion
