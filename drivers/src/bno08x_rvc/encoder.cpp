#include "imud/drivers/bno08x_rvc/encoder.hpp"

#include "bno08x_rvc/decoder.hpp"
#include "imud/drivers/byte_order.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace imud::drivers::bno08x_rvc {

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

std::int16_t counts(double v, double per_count) {
  return static_cast<std::int16_t>(std::clamp(std::lround(v / per_count), -32768L, 32767L));
}

}  // namespace

std::vector<std::uint8_t> encode_frame(std::uint8_t index, double yaw_deg, double pitch_deg, double roll_deg,
                                       const Eigen::Vector3d& accel_m_s2) {
  std::vector<std::uint8_t> f = {kHeaderByte, kHeaderByte, index};
  append_i16_le(f, counts(yaw_deg, 0.01));
  append_i16_le(f, counts(pitch_deg, 0.01));
  append_i16_le(f, counts(roll_deg, 0.01));
  for (int i = 0; i < 3; ++i) append_i16_le(f, counts(accel_m_s2[i], 1e-3 * fusion::kStandardGravity_m_s2));
  f.insert(f.end(), {0, 0, 0});
  f.push_back(checksum(f));
  return f;
}

void RvcEncoder::encode(const fusion::ImuSample& sample, std::vector<std::uint8_t>& out) {
  const Eigen::Vector3d ypr = yaw_pitch_roll_rad(attitude_.update(sample));
  if (!started_) {
    started_ = true;
    first_ns_ = next_frame_ns_ = sample.timestamp_ns;
  }
  if (sample.timestamp_ns < next_frame_ns_) return;
  // The index counts 10 ms periods since the first sample: a simulator slower than 100 Hz skips
  // indices, as a device's lost frames would.
  const std::int64_t index = (sample.timestamp_ns - first_ns_) / kFramePeriod_ns;
  const auto frame = encode_frame(static_cast<std::uint8_t>(index & 0xFF), ypr[0] * kDegPerRad, ypr[1] * kDegPerRad,
                                  ypr[2] * kDegPerRad, sample.accel_m_s2.value_or(Eigen::Vector3d::Zero()));
  out.insert(out.end(), frame.begin(), frame.end());
  next_frame_ns_ = first_ns_ + (index + 1) * kFramePeriod_ns;  // the first sample at or after the next 10 ms mark
}

}  // namespace imud::drivers::bno08x_rvc
