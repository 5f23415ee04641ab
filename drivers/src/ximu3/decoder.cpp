#include "ximu3/decoder.hpp"

#include "imud/drivers/byte_order.hpp"
#include "imud/fusion/imu_sample.hpp"

#include <charconv>
#include <cmath>
#include <numbers>
#include <string_view>
#include <vector>

namespace imud::drivers::ximu3 {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr std::size_t kMaxFields = 8;

std::size_t argument_count(char letter) {
  switch (letter) {
    case 'I': return 6;
    case 'M': return 3;
    case 'Q': return 4;
    default: return 0;
  }
}

Decoded<Message> build(char letter, std::uint64_t t_us, const std::array<double, kMaxFields>& a) {
  for (std::size_t i = 0; i < argument_count(letter); ++i)
    if (!std::isfinite(a[i])) return DecodeError::non_finite;
  switch (letter) {
    case 'I':
      return Message{Inertial{t_us, Eigen::Vector3d(a[0], a[1], a[2]) * kDegToRad,
                              Eigen::Vector3d(a[3], a[4], a[5]) * fusion::kStandardGravity_m_s2}};
    case 'M': return Message{Magnetometer{t_us, Eigen::Vector3d(a[0], a[1], a[2])}};
    default: return Message{Quaternion{t_us, {a[0], a[1], a[2], a[3]}}};
  }
}

Decoded<Message> decode_binary(std::span<const std::uint8_t> m) {
  const char letter = static_cast<char>(m[0] - 0x80);
  const std::size_t n = argument_count(letter);
  if (n == 0) return DecodeError::unsupported_message;
  const std::size_t size = 1 + 8 + 4 * n;
  if (m.size() < size) return DecodeError::truncated;
  if (m.size() > size) return DecodeError::oversized;
  std::array<double, kMaxFields> a{};
  for (std::size_t i = 0; i < n; ++i) a[i] = static_cast<double>(read_f32_le(m, 9 + 4 * i));
  return build(letter, read_u64_le(m, 1), a);
}

Decoded<Message> decode_ascii(std::string_view line) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (line.size() < 2 || line[1] != ',') return line.empty() ? DecodeError::truncated : DecodeError::unsupported_message;
  const char letter = line[0];
  const std::size_t n = argument_count(letter);
  if (n == 0) return DecodeError::unsupported_message;
  std::vector<std::string_view> fields;
  for (std::size_t start = 2;;) {
    const auto comma = line.find(',', start);
    fields.push_back(line.substr(start, comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
    if (fields.size() > n + 1) return DecodeError::oversized;
  }
  if (fields.size() < n + 1) return DecodeError::truncated;
  if (fields.size() > n + 1) return DecodeError::oversized;
  std::uint64_t t_us = 0;
  {
    const auto f = fields[0];
    const auto r = std::from_chars(f.data(), f.data() + f.size(), t_us);
    if (r.ec != std::errc() || r.ptr != f.data() + f.size()) return DecodeError::malformed;
  }
  std::array<double, kMaxFields> a{};
  for (std::size_t i = 0; i < n; ++i) {
    const auto f = fields[i + 1];
    const auto r = std::from_chars(f.data(), f.data() + f.size(), a[i]);
    if (r.ec != std::errc() || r.ptr != f.data() + f.size() || f.empty()) return DecodeError::malformed;
  }
  return build(letter, t_us, a);
}

}  // namespace

Decoded<Message> decode(std::span<const std::uint8_t> message) {
  if (message.empty()) return DecodeError::truncated;
  if (message[0] >= 0x80) return decode_binary(message);
  return decode_ascii(std::string_view(reinterpret_cast<const char*>(message.data()), message.size()));
}

}  // namespace imud::drivers::ximu3
