#include "bno08x_rvc/decoder.hpp"

#include "imud/drivers/byte_order.hpp"
#include "imud/fusion/imu_sample.hpp"

#include <cmath>
#include <numbers>

namespace imud::drivers::bno08x_rvc {

namespace {

// 0.01° per count: datasheet §1.3.5.2 ("provided in 0.01˚ increments, i.e. a report of 8734 is
// equivalent to 87.34˚").
constexpr double kRadPerCount = 0.01 * std::numbers::pi / 180.0;
// mg per count (§1.3.5.2 "presented in mg"); its own example turns -371 mg into -3.638 m/s², which
// is standard gravity.
constexpr double kM_s2PerCount = 1e-3 * fusion::kStandardGravity_m_s2;
constexpr int kMaxYawRollCounts = 18000;  // ±180°
constexpr int kMaxPitchCounts = 9000;     // ±90°

}  // namespace

std::uint8_t checksum(std::span<const std::uint8_t> frame) {
  unsigned sum = 0;
  for (std::size_t i = 2; i < kFrameSize - 1 && i < frame.size(); ++i) sum += frame[i];
  return static_cast<std::uint8_t>(sum & 0xFF);
}

Decoded<Frame> decode(std::span<const std::uint8_t> frame) {
  if (frame.size() < kFrameSize) return DecodeError::truncated;
  if (frame.size() > kFrameSize) return DecodeError::oversized;
  if (frame[0] != kHeaderByte || frame[1] != kHeaderByte) return DecodeError::bad_start;
  if (checksum(frame) != frame[kFrameSize - 1]) return DecodeError::bad_checksum;
  const int yaw = read_i16_le(frame, 3), pitch = read_i16_le(frame, 5), roll = read_i16_le(frame, 7);
  if (std::abs(yaw) > kMaxYawRollCounts || std::abs(roll) > kMaxYawRollCounts || std::abs(pitch) > kMaxPitchCounts)
    return DecodeError::malformed;
  Frame f;
  f.index = frame[2];
  f.yaw_rad = yaw * kRadPerCount;
  f.pitch_rad = pitch * kRadPerCount;
  f.roll_rad = roll * kRadPerCount;
  // The sensor's axes are right-handed with Z up out of the package (a device at rest reads about
  // +1000 mg on Z): FLU when the chip's X marking points forward, so no remap.
  f.accel_m_s2 = Eigen::Vector3d(read_i16_le(frame, 9), read_i16_le(frame, 11), read_i16_le(frame, 13)) * kM_s2PerCount;
  return f;
}

std::string describe_frame(std::span<const std::uint8_t>) { return "BNO08x UART-RVC frame"; }

Eigen::Vector4d quaternion_wxyz(double yaw_rad, double pitch_rad, double roll_rad) {
  const double cy = std::cos(yaw_rad / 2), sy = std::sin(yaw_rad / 2);
  const double cp = std::cos(pitch_rad / 2), sp = std::sin(pitch_rad / 2);
  const double cr = std::cos(roll_rad / 2), sr = std::sin(roll_rad / 2);
  return {cy * cp * cr + sy * sp * sr, cy * cp * sr - sy * sp * cr, cy * sp * cr + sy * cp * sr,
          sy * cp * cr - cy * sp * sr};
}

}  // namespace imud::drivers::bno08x_rvc
