#include "witmotion/decoder.hpp"

#include "imud/drivers/byte_order.hpp"
#include "imud/fusion/imu_sample.hpp"

#include <cstdio>
#include <numbers>

namespace imud::drivers::witmotion {

namespace {

constexpr double kFullScale = 32768.0;
constexpr double kDegToRad = std::numbers::pi / 180.0;

double word(std::span<const std::uint8_t> frame, int n) {
  return static_cast<double>(read_i16_le(frame, 2 + 2 * static_cast<std::size_t>(n)));
}

Eigen::Vector3d scaled3(std::span<const std::uint8_t> frame, double scale) {
  return Eigen::Vector3d(word(frame, 0), word(frame, 1), word(frame, 2)) * (scale / kFullScale);
}

}  // namespace

std::uint8_t checksum(std::span<const std::uint8_t> first_ten) {
  unsigned sum = 0;
  for (std::size_t i = 0; i < 10 && i < first_ten.size(); ++i) sum += first_ten[i];
  return static_cast<std::uint8_t>(sum & 0xFF);
}

namespace {

Decoded<Message> decode_ble(std::span<const std::uint8_t> frame, const DecodeOptions& options) {
  if (frame.size() < kBleFrameSize) return DecodeError::truncated;
  if (frame.size() > kBleFrameSize) return DecodeError::oversized;
  if (frame[1] == kBleCombined) {
    // word n of the packet is at 2 + 2n: the standard frame's word() with the same offset
    return Message{Combined{
        Eigen::Vector3d(word(frame, 0), word(frame, 1), word(frame, 2)) *
            (options.accel_range_g * fusion::kStandardGravity_m_s2 / kFullScale),
        Eigen::Vector3d(word(frame, 3), word(frame, 4), word(frame, 5)) * (options.gyro_range_deg_s * kDegToRad / kFullScale),
        Eigen::Vector3d(word(frame, 6), word(frame, 7), word(frame, 8)) * (std::numbers::pi / kFullScale)}};
  }
  const unsigned first = read_u16_le(frame, 2);
  // register r is word (r − first) of the eight after the register number, at 4 + 2 (r − first)
  auto reg = [&](unsigned r) { return static_cast<double>(read_i16_le(frame, 4 + 2 * static_cast<std::size_t>(r - first))); };
  auto holds = [&](unsigned from, unsigned to) { return first <= from && to < first + 8; };
  if (holds(0x3A, 0x3C)) {
    Mag m;
    m.register_reply = true;
    for (unsigned i = 0; i < 3; ++i) m.raw_counts[i] = static_cast<std::int16_t>(reg(0x3A + i));
    m.mag_uT = Eigen::Vector3d(reg(0x3A), reg(0x3B), reg(0x3C)) * options.mag_uT_per_count.value_or(kBleMag_uT_per_count);
    return Message{m};
  }
  if (holds(0x51, 0x54)) {
    Quaternion q;
    const double a = reg(0x51) / kFullScale, b = reg(0x52) / kFullScale;
    const double c = reg(0x53) / kFullScale, d = reg(0x54) / kFullScale;
    q.wxyz = options.quaternion_order == QuaternionOrder::wxyz ? std::array{a, b, c, d} : std::array{d, a, b, c};
    return Message{q};
  }
  return DecodeError::unsupported_message;
}

}  // namespace

std::string describe_frame(std::span<const std::uint8_t> frame) {
  char text[64];
  if (frame.size() >= 4 && frame[1] == kBleRegisters)
    std::snprintf(text, sizeof text, "WitMotion BLE register reply 0x%02X", read_u16_le(frame, 2));
  else if (frame.size() >= 2)
    std::snprintf(text, sizeof text, "WitMotion 0x%02X", frame[1]);
  else
    return "not WitMotion";
  return text;
}

Decoded<Message> decode(std::span<const std::uint8_t> frame, const DecodeOptions& options) {
  if (frame.size() < 2) return DecodeError::truncated;
  if (frame[0] != kStartByte) return DecodeError::bad_start;
  if (frame_size(frame[1]) == kBleFrameSize) return decode_ble(frame, options);
  if (frame.size() < kFrameSize) return DecodeError::truncated;
  if (frame.size() > kFrameSize) return DecodeError::oversized;
  if (checksum(frame) != frame[10]) return DecodeError::bad_checksum;
  switch (static_cast<FrameType>(frame[1])) {
    case FrameType::chip_time: {
      ChipTime t;
      t.year = 2000 + frame[2];
      t.month = frame[3];
      t.day = frame[4];
      t.hour = frame[5];
      t.minute = frame[6];
      t.second = frame[7];
      t.millisecond = read_u16_le(frame, 8);
      return Message{t};
    }
    case FrameType::accel:
      return Message{Accel{scaled3(frame, options.accel_range_g * fusion::kStandardGravity_m_s2), word(frame, 3) / 100.0}};
    case FrameType::gyro:
      return Message{Gyro{scaled3(frame, options.gyro_range_deg_s * kDegToRad)}};
    case FrameType::angle:
      return Message{Angle{scaled3(frame, std::numbers::pi)}};
    case FrameType::mag: {
      Mag m;
      m.raw_counts = {read_i16_le(frame, 2), read_i16_le(frame, 4), read_i16_le(frame, 6)};
      if (options.mag_uT_per_count)
        m.mag_uT = Eigen::Vector3d(word(frame, 0), word(frame, 1), word(frame, 2)) * *options.mag_uT_per_count;
      return Message{m};
    }
    case FrameType::quaternion: {
      Quaternion q;
      const double a = word(frame, 0) / kFullScale, b = word(frame, 1) / kFullScale;
      const double c = word(frame, 2) / kFullScale, d = word(frame, 3) / kFullScale;
      q.wxyz = options.quaternion_order == QuaternionOrder::wxyz ? std::array{a, b, c, d} : std::array{d, a, b, c};
      return Message{q};
    }
  }
  return DecodeError::unsupported_message;
}

}  // namespace imud::drivers::witmotion
