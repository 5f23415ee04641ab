#include "imud/drivers/ximu3/encoder.hpp"

#include "imud/drivers/byte_order.hpp"

#include <array>
#include <cstdio>
#include <numbers>
#include <string>

namespace imud::drivers::ximu3 {

namespace {

void append_message(char letter, std::uint64_t t_us, std::span<const double> args, Encoding encoding,
                    std::vector<std::uint8_t>& out) {
  if (encoding == Encoding::binary) {
    std::vector<std::uint8_t> m;
    m.push_back(static_cast<std::uint8_t>(0x80 + letter));
    append_u64_le(m, t_us);
    for (const double a : args) append_f32_le(m, static_cast<float>(a));
    append_stuffed(m, out);
    return;
  }
  std::string line = std::string(1, letter) + ',' + std::to_string(t_us);
  for (const double a : args) {
    std::array<char, 32> buf{};
    std::snprintf(buf.data(), buf.size(), ",%.6g", a);  // the device prints about 6 significant digits
    line += buf.data();
  }
  line += '\n';
  out.insert(out.end(), line.begin(), line.end());
}

}  // namespace

void append_stuffed(std::span<const std::uint8_t> message, std::vector<std::uint8_t>& out) {
  for (const auto b : message) {
    if (b == 0x0A) {
      out.push_back(0xDB);
      out.push_back(0xDC);
    } else if (b == 0xDB) {
      out.push_back(0xDB);
      out.push_back(0xDD);
    } else {
      out.push_back(b);
    }
  }
  out.push_back(0x0A);
}

void encode_sample(const fusion::ImuSample& sample, Encoding encoding, std::optional<double> mag_uT_per_unit,
                   std::vector<std::uint8_t>& out) {
  const auto t_us = static_cast<std::uint64_t>(sample.timestamp_ns < 0 ? 0 : sample.timestamp_ns / 1000);
  constexpr double kRadToDeg = 180.0 / std::numbers::pi;
  const Eigen::Vector3d g = sample.gyro_rad_s * kRadToDeg;
  const Eigen::Vector3d a = sample.accel_m_s2.value_or(Eigen::Vector3d::Zero()) / fusion::kStandardGravity_m_s2;
  const std::array<double, 6> inertial = {g.x(), g.y(), g.z(), a.x(), a.y(), a.z()};
  append_message('I', t_us, inertial, encoding, out);
  if (sample.mag_uT && mag_uT_per_unit && *mag_uT_per_unit > 0.0) {
    const Eigen::Vector3d m = *sample.mag_uT / *mag_uT_per_unit;
    const std::array<double, 3> mag = {m.x(), m.y(), m.z()};
    append_message('M', t_us, mag, encoding, out);
  }
}

}  // namespace imud::drivers::ximu3
