#include "imud/drivers/witmotion/encoder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace imud::drivers::witmotion {

namespace {

std::int16_t to_word(double value, double full_scale) {
  const double counts = std::round(value / full_scale * 32768.0);
  if (!std::isfinite(counts)) return 0;
  return static_cast<std::int16_t>(std::clamp(counts, -32768.0, 32767.0));
}

}  // namespace

std::array<std::uint8_t, kFrameSize> encode_frame(FrameType type, const std::array<std::int16_t, 4>& words) {
  std::array<std::uint8_t, kFrameSize> f{};
  f[0] = kStartByte;
  f[1] = static_cast<std::uint8_t>(type);
  for (std::size_t i = 0; i < 4; ++i) {
    const auto u = static_cast<std::uint16_t>(words[i]);
    f[2 + 2 * i] = static_cast<std::uint8_t>(u & 0xFF);
    f[3 + 2 * i] = static_cast<std::uint8_t>(u >> 8);
  }
  f[10] = checksum(f);
  return f;
}

void encode_sample(const fusion::ImuSample& sample, const DecodeOptions& options, std::vector<std::uint8_t>& out) {
  auto put = [&](FrameType type, const Eigen::Vector3d& v, double full_scale) {
    const auto f = encode_frame(type, {to_word(v.x(), full_scale), to_word(v.y(), full_scale), to_word(v.z(), full_scale), 0});
    out.insert(out.end(), f.begin(), f.end());
  };
  if (sample.accel_m_s2) put(FrameType::accel, *sample.accel_m_s2, options.accel_range_g * fusion::kStandardGravity_m_s2);
  put(FrameType::gyro, sample.gyro_rad_s, options.gyro_range_deg_s * std::numbers::pi / 180.0);
  if (sample.mag_uT && options.mag_uT_per_count && *options.mag_uT_per_count > 0.0)
    put(FrameType::mag, *sample.mag_uT, 32768.0 * *options.mag_uT_per_count);
}

}  // namespace imud::drivers::witmotion
