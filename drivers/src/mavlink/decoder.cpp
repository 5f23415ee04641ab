#include "imud/drivers/mavlink/decoder.hpp"

#include "imud/drivers/byte_order.hpp"
#include "imud/drivers/mavlink/crc.hpp"
#include "imud/fusion/imu_sample.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace imud::drivers::mavlink {

namespace {

constexpr std::size_t kHighresLength = 63;
constexpr std::size_t kScaledLength = 24;
constexpr std::size_t kMaxPayload = 255;

Eigen::Vector3d frd_to_flu(double x, double y, double z) { return {x, -y, -z}; }

Decoded<ImuMessage> decode_highres(std::span<const std::uint8_t> p, ImuMessage m) {
  auto f = [&](std::size_t at) { return static_cast<double>(read_f32_le(p, at)); };
  m.time_ticks = read_u64_le(p, 0);
  m.time_is_us = true;
  const std::uint16_t updated = read_u16_le(p, 60);
  m.accel_m_s2 = frd_to_flu(f(8), f(12), f(16));
  m.gyro_rad_s = frd_to_flu(f(20), f(24), f(28));
  const Eigen::Vector3d mag_uT = frd_to_flu(f(32), f(36), f(40)) * 100.0;  // gauss → µT
  m.accel_valid = (updated & 0x007) == 0x007;
  m.gyro_valid = (updated & 0x038) == 0x038;
  if ((updated & 0x1C0) == 0x1C0) m.mag_uT = mag_uT;
  if (updated & 0x1000) m.temperature_c = f(56);  // bit 12: temperature
  if ((m.gyro_valid && !m.gyro_rad_s.allFinite()) || (m.accel_valid && !m.accel_m_s2.allFinite()) ||
      (m.mag_uT && !m.mag_uT->allFinite()))
    return DecodeError::non_finite;
  return m;
}

Decoded<ImuMessage> decode_scaled(std::span<const std::uint8_t> p, ImuMessage m) {
  auto i = [&](std::size_t at) { return static_cast<double>(read_i16_le(p, at)); };
  m.time_ticks = read_u32_le(p, 0);
  m.time_is_us = false;
  m.accel_m_s2 = frd_to_flu(i(4), i(6), i(8)) * (fusion::kStandardGravity_m_s2 * 1e-3);
  m.gyro_rad_s = frd_to_flu(i(10), i(12), i(14)) * 1e-3;
  const Eigen::Vector3d mag_uT = frd_to_flu(i(16), i(18), i(20)) * 0.1;  // milligauss → µT
  if (!mag_uT.isZero(0.0)) m.mag_uT = mag_uT;  // a device without magnetometer sends zeros
  const std::int16_t cdeg = read_i16_le(p, 22);
  if (cdeg != 0) m.temperature_c = cdeg / 100.0;  // 0 means "no temperature" (common.xml)
  return m;
}

}  // namespace

std::optional<std::uint8_t> crc_extra(std::uint32_t msgid) {
  switch (msgid) {
    case kMsgHeartbeat: return 50;
    case kMsgScaledImu: return 170;
    case kMsgHighresImu: return 93;
    case kMsgScaledImu2: return 76;
    case kMsgScaledImu3: return 46;
    default: return std::nullopt;
  }
}

std::optional<std::size_t> payload_length(std::uint32_t msgid) {
  switch (msgid) {
    case kMsgHeartbeat: return 9;
    case kMsgScaledImu:
    case kMsgScaledImu2:
    case kMsgScaledImu3: return kScaledLength;
    case kMsgHighresImu: return kHighresLength;
    default: return std::nullopt;
  }
}

Decoded<ImuMessage> decode(std::span<const std::uint8_t> frame) {
  if (frame.size() < kHeaderSize + kChecksumSize) return DecodeError::truncated;
  if (frame[0] != kStartV2) return DecodeError::bad_start;
  const std::uint8_t len = frame[1];
  const std::uint8_t incompat = frame[2];
  if ((incompat & ~kIncompatSigned) != 0) return DecodeError::malformed;
  const std::size_t total = frame_length(len, incompat);
  if (frame.size() < total) return DecodeError::truncated;
  if (frame.size() > total) return DecodeError::oversized;
  ImuMessage m;
  m.seq = frame[4];
  m.sysid = frame[5];
  m.compid = frame[6];
  m.msgid = frame[7] | (frame[8] << 8) | (static_cast<std::uint32_t>(frame[9]) << 16);
  const auto extra = crc_extra(m.msgid);
  if (!extra) return DecodeError::unsupported_message;
  const std::uint16_t crc = crc_accumulate(*extra, crc16_mcrf4xx(frame.subspan(1, kHeaderSize - 1 + len)));
  if (crc != read_u16_le(frame, kHeaderSize + len)) return DecodeError::bad_checksum;
  // A sender may cut trailing zeros off the payload; extension fields a newer sender adds are
  // beyond the length imud knows and are ignored.
  std::array<std::uint8_t, kMaxPayload> payload{};
  const auto wire = frame.subspan(kHeaderSize, len);
  std::copy(wire.begin(), wire.end(), payload.begin());
  const std::span<const std::uint8_t> p(payload);
  switch (m.msgid) {
    case kMsgHighresImu: return decode_highres(p, m);
    case kMsgScaledImu:
    case kMsgScaledImu2:
    case kMsgScaledImu3: return decode_scaled(p, m);
    default: return DecodeError::unsupported_message;
  }
}

}  // namespace imud::drivers::mavlink
