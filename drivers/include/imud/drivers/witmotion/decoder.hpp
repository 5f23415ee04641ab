#pragma once
// WitMotion standard protocol: pure decoder of one 11-byte frame (PROTOCOLS.md). Raw int16 words
// become SI exactly here, with the device's configured ranges.

#include "imud/drivers/decode_result.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <variant>

namespace imud::drivers::witmotion {

inline constexpr std::size_t kFrameSize = 11;
inline constexpr std::uint8_t kStartByte = 0x55;

enum class FrameType : std::uint8_t {
  chip_time = 0x50,
  accel = 0x51,
  gyro = 0x52,
  angle = 0x53,
  mag = 0x54,
  quaternion = 0x59,
};

/// Which of the four 0x59 words is the scalar: the vendor does not say (PROTOCOLS.md). Its SDK names
/// them q0…q3, the usual scalar-first naming, so that is the default; a third-party library
/// documents X, Y, Z, W.
enum class QuaternionOrder { wxyz, xyzw };

struct DecodeOptions {
  double accel_range_g = 16.0;        // register 0x21 on the device
  double gyro_range_deg_s = 2000.0;   // register 0x20 on the device
  QuaternionOrder quaternion_order = QuaternionOrder::wxyz;
  /// µT per magnetometer count. The SDK gives no scale, so magnetometer frames only become µT
  /// when this is set; otherwise the raw counts are decoded and the sample has no mag.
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
};
struct Quaternion {
  std::array<double, 4> wxyz{};  // the device's own orientation estimate, scalar first
};

using Message = std::variant<ChipTime, Accel, Gyro, Angle, Mag, Quaternion>;

/// One frame of exactly kFrameSize bytes: start byte, checksum, then the type. Unknown types (e.g.
/// 0x55 port status, 0x56 pressure) are unsupported_message.
Decoded<Message> decode(std::span<const std::uint8_t> frame, const DecodeOptions& options = {});

/// Low byte of the sum of the first 10 bytes.
std::uint8_t checksum(std::span<const std::uint8_t> first_ten);

}  // namespace imud::drivers::witmotion
