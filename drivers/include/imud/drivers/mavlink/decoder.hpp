#pragma once
// MAVLink v2: pure decoder of one whole frame (PROTOCOLS.md; mavlink.io serialization guide).
// Decodes HIGHRES_IMU (105) and SCALED_IMU / SCALED_IMU2 / SCALED_IMU3 (26 / 116 / 129); any other
// valid frame is unsupported_message.
//
// Body frame: MAVLink's is FRD (x forward, y right, z down). imud's body convention is FLU (x forward,
// y left, z up), a rotation of π about x: every vector becomes (x, −y, −z). At rest and level an FRD
// accelerometer reads (0, 0, −g); in FLU that is (0, 0, +g), the specific force imud expects.
// Units: milli-g × 9.80665e-3 → m/s², mrad/s × 1e-3 → rad/s, gauss × 100 → µT, milligauss × 0.1 → µT.

#include "imud/drivers/decode_result.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <span>

namespace imud::drivers::mavlink {

inline constexpr std::uint8_t kStartV2 = 0xFD;
inline constexpr std::uint8_t kStartV1 = 0xFE;
inline constexpr std::size_t kHeaderSize = 10;  // start … msgid
inline constexpr std::size_t kChecksumSize = 2;
inline constexpr std::size_t kSignatureSize = 13;
inline constexpr std::uint8_t kIncompatSigned = 0x01;

inline constexpr std::uint32_t kMsgHeartbeat = 0;
inline constexpr std::uint32_t kMsgScaledImu = 26;
inline constexpr std::uint32_t kMsgHighresImu = 105;
inline constexpr std::uint32_t kMsgScaledImu2 = 116;
inline constexpr std::uint32_t kMsgScaledImu3 = 129;

/// CRC_EXTRA of the messages imud frames (the IMU messages and HEARTBEAT, so a stream from a flight
/// controller is recognised); nullopt for other ids, whose checksums cannot be checked.
std::optional<std::uint8_t> crc_extra(std::uint32_t msgid);
/// Full (untruncated) payload length of those messages.
std::optional<std::size_t> payload_length(std::uint32_t msgid);

/// Total frame length given the header's len and incompat_flags bytes.
constexpr std::size_t frame_length(std::uint8_t payload_len, std::uint8_t incompat_flags) {
  return kHeaderSize + payload_len + kChecksumSize + ((incompat_flags & kIncompatSigned) ? kSignatureSize : 0);
}

struct ImuMessage {
  std::uint32_t msgid = 0;
  std::uint8_t sysid = 0, compid = 0, seq = 0;
  /// time_usec (HIGHRES_IMU) or time_boot_ms (SCALED_IMU*), as sent.
  std::uint64_t time_ticks = 0;
  bool time_is_us = false;  // true: µs ticks, false: ms ticks (a u32 that wraps)
  Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();  // FLU
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();  // FLU
  bool accel_valid = true;
  bool gyro_valid = true;
  std::optional<Eigen::Vector3d> mag_uT;  // FLU; absent when not updated or all zero (no magnetometer)
  std::optional<double> temperature_c;
};

/// One frame exactly as framed: header, payload (possibly truncated: zero-filled), checksum and, for
/// signed frames, the signature (not verified: imud does not hold keys).
Decoded<ImuMessage> decode(std::span<const std::uint8_t> frame);

}  // namespace imud::drivers::mavlink
