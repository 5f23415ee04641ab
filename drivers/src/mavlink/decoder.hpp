#pragma once
// MAVLink v1 and v2: pure decoder of one whole frame (mavlink.io serialization guide). Decodes
// HIGHRES_IMU (105), SCALED_IMU / SCALED_IMU2 / SCALED_IMU3 (26 / 116 / 129) and RAW_IMU (27); any
// other valid frame is unsupported_message.
//   v2: 0xFD, len, incompat, compat, seq, sysid, compid, msgid (3 bytes), payload, CRC [, signature]
//   v1: 0xFE, len, seq, sysid, compid, msgid (1 byte), payload, CRC
// The CRC (CRC-16/MCRF4XX over everything after the start byte, then the message's CRC_EXTRA) is the
// same in both.
//
// RAW_IMU: common.xml calls its fields "raw", but ArduPilot (GCS_MAVLINK::send_raw_imu,
// libraries/GCS_MAVLink/GCS_Common.cpp) fills it with the first IMU's scaled values, exactly as
// SCALED_IMU: accel × 1000 / GRAVITY_MSS (milli-g), gyro × 1000 (mrad/s), compass field (milligauss,
// ArduPilot's compass unit), temperature × 100 (cdegC, extension), time_usec = micros64() since
// boot; it sends RAW_IMU by default and SCALED_IMU only on request. So RAW_IMU is decoded with
// those units by default (RawImuUnits::ardupilot); an autopilot that sends real counts needs
// RawImuUnits::counts, which leaves RAW_IMU unused (counted, reported) since counts have no scale.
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
#include <string>
#include <string_view>

namespace imud::drivers::mavlink {

inline constexpr std::uint8_t kStartV2 = 0xFD;
inline constexpr std::uint8_t kStartV1 = 0xFE;
inline constexpr std::size_t kHeaderSize = 10;  // v2: start … msgid
inline constexpr std::size_t kHeaderSizeV1 = 6;  // v1: start, len, seq, sysid, compid, msgid
inline constexpr std::size_t kChecksumSize = 2;
inline constexpr std::size_t kSignatureSize = 13;
inline constexpr std::uint8_t kIncompatSigned = 0x01;

inline constexpr std::uint32_t kMsgHeartbeat = 0;
inline constexpr std::uint32_t kMsgScaledImu = 26;
inline constexpr std::uint32_t kMsgRawImu = 27;
inline constexpr std::uint32_t kMsgHighresImu = 105;
inline constexpr std::uint32_t kMsgScaledImu2 = 116;
inline constexpr std::uint32_t kMsgScaledImu3 = 129;

/// CRC_EXTRA of the messages imud frames: the IMU messages, and the messages PX4 and ArduPilot send
/// beside them (checked against real captures), so a stream of a flight controller is recognised
/// and its other messages can be named; nullopt for other ids, whose checksums cannot be checked.
std::optional<std::uint8_t> crc_extra(std::uint32_t msgid);
/// Full payload length (with the extensions imud reads) of the IMU messages and HEARTBEAT.
std::optional<std::size_t> payload_length(std::uint32_t msgid);
/// The one payload length of a message crc_extra() knows in MAVLink v1 (no extensions, no cut zeros).
std::optional<std::size_t> v1_payload_length(std::uint32_t msgid);
/// The message's name in common.xml ("HEARTBEAT"), or empty for an id crc_extra() does not know.
std::string_view message_name(std::uint32_t msgid);

/// Total v2 frame length given the header's len and incompat_flags bytes.
constexpr std::size_t frame_length(std::uint8_t payload_len, std::uint8_t incompat_flags) {
  return kHeaderSize + payload_len + kChecksumSize + ((incompat_flags & kIncompatSigned) ? kSignatureSize : 0);
}
constexpr std::size_t frame_length_v1(std::uint8_t payload_len) { return kHeaderSizeV1 + payload_len + kChecksumSize; }

/// The header fields of a frame of either version (no checks beyond the start byte and the size).
struct WireHeader {
  int version = 2;
  std::uint8_t len = 0, seq = 0, sysid = 0, compid = 0;
  std::uint32_t msgid = 0;
  std::size_t payload_offset = kHeaderSize;
};
std::optional<WireHeader> read_header(std::span<const std::uint8_t> frame);

/// How to read RAW_IMU (see the header comment).
enum class RawImuUnits { ardupilot, counts };
struct DecodeOptions {
  RawImuUnits raw_imu = RawImuUnits::ardupilot;
};

struct ImuMessage {
  std::uint32_t msgid = 0;
  std::uint8_t sysid = 0, compid = 0, seq = 0;
  int version = 2;  // MAVLink 1 or 2
  /// time_usec (HIGHRES_IMU, RAW_IMU) or time_boot_ms (SCALED_IMU*), as sent.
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
Decoded<ImuMessage> decode(std::span<const std::uint8_t> frame, const DecodeOptions& options = {});

/// What a valid frame is, for saying which frames a stream holds: "MAVLink 2 HEARTBEAT (0)".
std::string describe_frame(std::span<const std::uint8_t> frame);

}  // namespace imud::drivers::mavlink
