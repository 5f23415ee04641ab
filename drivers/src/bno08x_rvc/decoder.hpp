#pragma once
// Bosch/CEVA BNO08x (BNO080, BNO085, BNO086) in UART-RVC mode: pure decoder of one 19-byte frame
// (BNO080 datasheet 1000-3927 §1.3.5.2, docs/protocols.md):
//   0xAA 0xAA, index (u8, +1 per frame), yaw, pitch, roll (int16 LE, 0.01°), x, y, z acceleration
//   (int16 LE, mg), three reserved bytes (zero; later datasheets name the first two "motion
//   intent" and "motion request"), checksum (low byte of the sum of bytes 2…17).
// The angles are the device's own orientation: yaw about Z (since reset: RVC uses no
// magnetometer), then pitch about Y, then roll about X. Counts become SI exactly here.

#include "imud/drivers/decode_result.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <string>

namespace imud::drivers::bno08x_rvc {

inline constexpr std::size_t kFrameSize = 19;
inline constexpr std::uint8_t kHeaderByte = 0xAA;
/// The datasheet's output rate (§1.3.5.2: "transmits the following data at a rate of 100Hz").
inline constexpr std::int64_t kFramePeriod_ns = 10'000'000;

struct Frame {
  std::uint8_t index = 0;
  double yaw_rad = 0, pitch_rad = 0, roll_rad = 0;
  Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();  // specific force, sensor axes (FLU: see decoder.cpp)
};

/// Checks header, size, checksum and the datasheet's angle ranges (yaw and roll ±180°, pitch ±90°).
Decoded<Frame> decode(std::span<const std::uint8_t> frame);
/// Low byte of the sum of bytes 2…17 of a frame.
std::uint8_t checksum(std::span<const std::uint8_t> frame);
/// For the no-samples diagnosis (every valid frame is used, so this names what was seen).
std::string describe_frame(std::span<const std::uint8_t> frame);

/// q_world_body (w, x, y, z) of the device's angles: Rz(yaw)·Ry(pitch)·Rx(roll).
Eigen::Vector4d quaternion_wxyz(double yaw_rad, double pitch_rad, double roll_rad);

}  // namespace imud::drivers::bno08x_rvc
