#include "vectornav/decoder.hpp"

#include "imud/drivers/ned_frd.hpp"
#include "vectornav/binary.hpp"

#include <Eigen/Geometry>

#include <array>
#include <charconv>
#include <cmath>
#include <numbers>

namespace imud::drivers::vectornav {

namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

std::optional<unsigned> hex(std::string_view s) {
  unsigned v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v, 16);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

/// The sensor's x forward, y right, z down as FLU: (x, −y, −z).
Eigen::Vector3d flu(double x, double y, double z) { return flu_from_frd({x, y, z}); }

}  // namespace

Eigen::Vector4d enu_flu_from_ypr_deg(double yaw_deg, double pitch_deg, double roll_deg) {
  return enu_flu_from_ned_frd(Eigen::AngleAxisd(yaw_deg * kRadPerDeg, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(pitch_deg * kRadPerDeg, Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(roll_deg * kRadPerDeg, Eigen::Vector3d::UnitX()));
}

std::uint8_t xor8(std::string_view covered) {
  std::uint8_t x = 0;
  for (const char c : covered) x = static_cast<std::uint8_t>(x ^ static_cast<std::uint8_t>(c));
  return x;
}

std::uint16_t crc16(std::span<const std::uint8_t> covered) {
  // CRC-16-CCITT (polynomial 0x1021, initial value 0, MSB first) two bytes at a time: the same
  // function as UM001 §4.3.5's byte-wise code (tests/serial/vectornav_binary_test.cpp compares
  // them) at half its chain of dependent steps; the CRC is most of a binary packet's decoding time.
  // kOne[i]: the register after byte i from 0. As the CRC is linear, two bytes b0 b1 on register c
  // give kTwo[w >> 8] ^ kOne[w & 0xFF] with w = c ^ (b0 << 8 | b1), where kTwo[i] is kOne[i] run
  // through one more zero byte.
  struct Tables {
    std::array<std::uint16_t, 256> one{}, two{};
  };
  static constexpr Tables kTables = [] {
    Tables t;
    for (unsigned i = 0; i < 256; ++i) {
      auto c = static_cast<std::uint16_t>(i << 8);
      for (int bit = 0; bit < 8; ++bit) c = static_cast<std::uint16_t>((c & 0x8000U) ? (c << 1) ^ 0x1021U : (c << 1));
      t.one[i] = c;
    }
    for (unsigned i = 0; i < 256; ++i)
      t.two[i] = static_cast<std::uint16_t>((t.one[i] << 8) ^ t.one[t.one[i] >> 8]);
    return t;
  }();
  std::uint16_t crc = 0;
  std::size_t i = 0;
  for (; i + 1 < covered.size(); i += 2) {
    const auto w = static_cast<std::uint16_t>(crc ^ (covered[i] << 8 | covered[i + 1]));
    crc = static_cast<std::uint16_t>(kTables.two[w >> 8] ^ kTables.one[w & 0xFF]);
  }
  if (i < covered.size()) crc = static_cast<std::uint16_t>((crc << 8) ^ kTables.one[((crc >> 8) ^ covered[i]) & 0xFF]);
  return crc;
}

std::uint16_t crc16(std::string_view covered) {
  return crc16(std::span(reinterpret_cast<const std::uint8_t*>(covered.data()), covered.size()));
}

bool checksum_ok(std::string_view line) {
  const auto star = line.rfind('*');
  if (line.empty() || line[0] != '$' || star == std::string_view::npos) return false;
  const std::string_view covered = line.substr(1, star - 1), sum = line.substr(star + 1);
  const auto v = hex(sum);
  if (!v) return false;
  if (sum.size() == 2) return *v == xor8(covered);
  if (sum.size() == 4) return *v == crc16(covered);
  return false;
}

Decoded<Message> decode(std::span<const std::uint8_t> bytes) {
  if (!bytes.empty() && bytes[0] == kBinarySync) return decode_binary(bytes);
  const std::string_view line(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (line.size() > kMaxLine) return DecodeError::oversized;
  if (line.size() < 9 || line.substr(0, 3) != "$VN") return DecodeError::bad_start;
  const auto star = line.rfind('*');
  if (star == std::string_view::npos) return DecodeError::truncated;
  if (!checksum_ok(line)) return DecodeError::bad_checksum;
  const std::string_view covered = line.substr(1, star - 1);
  const std::string_view header = covered.substr(0, covered.find(','));
  const bool ymr = header == "VNYMR", imu = header == "VNIMU";
  if (!ymr && !imu) return DecodeError::unsupported_message;
  std::array<double, 12> v{};
  const std::size_t wanted = ymr ? 12 : 11;
  std::size_t n = 0;
  std::size_t at = header.size();
  while (at < covered.size() && covered[at] == ',') {
    ++at;
    const auto end = std::min(covered.find(',', at), covered.size());
    if (n >= wanted) return DecodeError::malformed;
    std::string_view field = covered.substr(at, end - at);
    if (!field.empty() && field[0] == '+') field.remove_prefix(1);  // from_chars takes no '+'
    double x = 0;
    const auto r = std::from_chars(field.data(), field.data() + field.size(), x);
    if (r.ec != std::errc() || r.ptr != field.data() + field.size()) return DecodeError::malformed;
    if (n < v.size()) v[n] = x;
    ++n;
    at = end;
  }
  if (n != wanted) return DecodeError::malformed;
  for (std::size_t i = 0; i < 9 + (ymr ? 3 : 0) && i < v.size(); ++i)
    if (!std::isfinite(v[i])) return DecodeError::non_finite;
  Message m;
  m.header = ymr ? "VNYMR" : "VNIMU";
  const std::size_t o = ymr ? 3 : 0;  // VNYMR starts with yaw, pitch, roll
  m.mag_uT = Eigen::Vector3d(flu(v[o], v[o + 1], v[o + 2]) * kUtPerGauss);
  m.accel_m_s2 = flu(v[o + 3], v[o + 4], v[o + 5]);
  m.gyro_rad_s = flu(v[o + 6], v[o + 7], v[o + 8]);
  if (ymr) m.device_q_enu_flu_wxyz = enu_flu_from_ypr_deg(v[0], v[1], v[2]);
  return m;
}

std::string describe_frame(std::span<const std::uint8_t> bytes) {
  if (!bytes.empty() && bytes[0] == kBinarySync) {
    const auto layout = binary_layout(bytes);
    return "VectorNav binary " + (layout.status == LayoutResult::Status::ok ? describe_groups(layout.layout) : layout.unknown);
  }
  const std::string_view line(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  const auto comma = line.find_first_of(",*");
  return "VectorNav " + std::string(line.substr(1, std::min<std::size_t>(comma == std::string_view::npos ? 8 : comma - 1, 8)));
}

}  // namespace imud::drivers::vectornav
