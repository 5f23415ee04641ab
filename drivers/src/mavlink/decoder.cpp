#include "mavlink/decoder.hpp"

#include "imud/drivers/byte_order.hpp"
#include "mavlink/crc.hpp"
#include "imud/fusion/imu_sample.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace imud::drivers::mavlink {

namespace {

constexpr std::size_t kHighresLength = 63;
constexpr std::size_t kScaledLength = 24;
constexpr std::size_t kRawLength = 29;  // with the extensions id (u8) and temperature (i16, cdegC)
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

namespace {

struct KnownMessage {
  std::uint32_t id;
  std::uint8_t crc_extra;
  std::uint8_t v1_length;  // the payload length without extensions: what MAVLink 1 sends
  std::string_view name;
};

// CRC_EXTRA and base payload length from common.xml / ardupilotmega.xml; every entry's CRC_EXTRA was
// seen to check in the real captures of tests/data/real/mavlink (PX4, ArduPilot, ArduPlane SITL),
// and so was its v1 length, except ATTITUDE_QUATERNION, ACTUATOR_CONTROL_TARGET, BATTERY_STATUS,
// ESTIMATOR_STATUS and EXTENDED_SYS_STATE, which came as v2 only (their lengths are common.xml's).
constexpr std::array kKnownMessages = {
    KnownMessage{0, 50, 9, "HEARTBEAT"},          KnownMessage{1, 124, 31, "SYS_STATUS"},
    KnownMessage{2, 137, 12, "SYSTEM_TIME"},       KnownMessage{22, 220, 25, "PARAM_VALUE"},
    KnownMessage{24, 24, 30, "GPS_RAW_INT"},       KnownMessage{26, 170, 22, "SCALED_IMU"},
    KnownMessage{27, 144, 26, "RAW_IMU"},          KnownMessage{29, 115, 14, "SCALED_PRESSURE"},
    KnownMessage{30, 39, 28, "ATTITUDE"},          KnownMessage{31, 246, 32, "ATTITUDE_QUATERNION"},
    KnownMessage{32, 185, 28, "LOCAL_POSITION_NED"}, KnownMessage{33, 104, 28, "GLOBAL_POSITION_INT"},
    KnownMessage{35, 244, 22, "RC_CHANNELS_RAW"},  KnownMessage{36, 222, 21, "SERVO_OUTPUT_RAW"},
    KnownMessage{42, 28, 2, "MISSION_CURRENT"},   KnownMessage{62, 183, 26, "NAV_CONTROLLER_OUTPUT"},
    KnownMessage{65, 118, 42, "RC_CHANNELS"},      KnownMessage{74, 20, 20, "VFR_HUD"},
    KnownMessage{105, 93, 62, "HIGHRES_IMU"},      KnownMessage{111, 34, 16, "TIMESYNC"},
    KnownMessage{116, 76, 22, "SCALED_IMU2"},      KnownMessage{129, 46, 22, "SCALED_IMU3"},
    KnownMessage{136, 1, 22, "TERRAIN_REPORT"},    KnownMessage{140, 181, 41, "ACTUATOR_CONTROL_TARGET"},
    KnownMessage{141, 47, 32, "ALTITUDE"},         KnownMessage{147, 154, 36, "BATTERY_STATUS"},
    KnownMessage{152, 208, 4, "MEMINFO"},         KnownMessage{163, 127, 28, "AHRS"},
    KnownMessage{164, 154, 44, "SIMSTATE"},        KnownMessage{165, 21, 3, "HWSTATUS"},
    KnownMessage{168, 1, 12, "WIND"},              KnownMessage{178, 47, 24, "AHRS2"},
    KnownMessage{182, 229, 40, "AHRS3"},           KnownMessage{193, 71, 22, "EKF_STATUS_REPORT"},
    KnownMessage{230, 163, 42, "ESTIMATOR_STATUS"}, KnownMessage{241, 90, 32, "VIBRATION"},
    KnownMessage{242, 104, 52, "HOME_POSITION"},   KnownMessage{245, 130, 2, "EXTENDED_SYS_STATE"},
    KnownMessage{253, 83, 51, "STATUSTEXT"},
};

const KnownMessage* known(std::uint32_t msgid) {
  for (const auto& m : kKnownMessages)
    if (m.id == msgid) return &m;
  return nullptr;
}

/// RAW_IMU as ArduPilot fills it (see the header): the units of SCALED_IMU, a µs time.
Decoded<ImuMessage> decode_raw_ardupilot(std::span<const std::uint8_t> p, ImuMessage m) {
  auto i = [&](std::size_t at) { return static_cast<double>(read_i16_le(p, at)); };
  m.time_ticks = read_u64_le(p, 0);
  m.time_is_us = true;
  m.accel_m_s2 = frd_to_flu(i(8), i(10), i(12)) * (fusion::kStandardGravity_m_s2 * 1e-3);
  m.gyro_rad_s = frd_to_flu(i(14), i(16), i(18)) * 1e-3;
  const Eigen::Vector3d mag_uT = frd_to_flu(i(20), i(22), i(24)) * 0.1;  // milligauss → µT
  if (!mag_uT.isZero(0.0)) m.mag_uT = mag_uT;  // ArduPilot sends zeros without a compass
  const std::int16_t cdeg = read_i16_le(p, 27);
  if (cdeg != 0) m.temperature_c = cdeg / 100.0;
  return m;
}

}  // namespace

std::optional<std::uint8_t> crc_extra(std::uint32_t msgid) {
  const auto* m = known(msgid);
  return m ? std::optional(m->crc_extra) : std::nullopt;
}

std::string_view message_name(std::uint32_t msgid) {
  const auto* m = known(msgid);
  return m ? m->name : std::string_view{};
}

std::optional<std::size_t> payload_length(std::uint32_t msgid) {
  switch (msgid) {
    case kMsgHeartbeat: return 9;
    case kMsgScaledImu:
    case kMsgScaledImu2:
    case kMsgScaledImu3: return kScaledLength;
    case kMsgRawImu: return kRawLength;
    case kMsgHighresImu: return kHighresLength;
    default: return std::nullopt;
  }
}

std::optional<std::size_t> v1_payload_length(std::uint32_t msgid) {
  const auto* m = known(msgid);
  return m ? std::optional<std::size_t>(m->v1_length) : std::nullopt;
}

std::optional<WireHeader> read_header(std::span<const std::uint8_t> frame) {
  WireHeader h;
  if (frame.size() >= kHeaderSize && frame[0] == kStartV2) {
    h.version = 2;
    h.len = frame[1];
    h.seq = frame[4];
    h.sysid = frame[5];
    h.compid = frame[6];
    h.msgid = frame[7] | (frame[8] << 8) | (static_cast<std::uint32_t>(frame[9]) << 16);
    h.payload_offset = kHeaderSize;
    return h;
  }
  if (frame.size() >= kHeaderSizeV1 && frame[0] == kStartV1) {
    h.version = 1;
    h.len = frame[1];
    h.seq = frame[2];
    h.sysid = frame[3];
    h.compid = frame[4];
    h.msgid = frame[5];
    h.payload_offset = kHeaderSizeV1;
    return h;
  }
  return std::nullopt;
}

Decoded<ImuMessage> decode(std::span<const std::uint8_t> frame, const DecodeOptions& options) {
  if (frame.empty()) return DecodeError::truncated;
  if (frame[0] != kStartV2 && frame[0] != kStartV1) return DecodeError::bad_start;
  const auto header = read_header(frame);
  if (!header) return DecodeError::truncated;
  std::size_t total = frame_length_v1(header->len);
  if (header->version == 2) {
    const std::uint8_t incompat = frame[2];
    if ((incompat & ~kIncompatSigned) != 0) return DecodeError::malformed;
    total = frame_length(header->len, incompat);
  }
  if (frame.size() < total) return DecodeError::truncated;
  if (frame.size() > total) return DecodeError::oversized;
  ImuMessage m;
  m.version = header->version;
  m.seq = header->seq;
  m.sysid = header->sysid;
  m.compid = header->compid;
  m.msgid = header->msgid;
  const auto extra = crc_extra(m.msgid);
  if (!extra) return DecodeError::unsupported_message;
  const std::size_t end = header->payload_offset + header->len;
  const std::uint16_t crc = crc_accumulate(*extra, crc16_mcrf4xx(frame.subspan(1, end - 1)));
  if (crc != read_u16_le(frame, end)) return DecodeError::bad_checksum;
  // A v2 sender may cut trailing zeros off the payload, and a v1 frame has no extension fields:
  // both are zero-filled. Extension fields a newer sender adds beyond what imud knows are ignored.
  std::array<std::uint8_t, kMaxPayload> payload{};
  const auto wire = frame.subspan(header->payload_offset, header->len);
  std::copy(wire.begin(), wire.end(), payload.begin());
  const std::span<const std::uint8_t> p(payload);
  switch (m.msgid) {
    case kMsgHighresImu: return decode_highres(p, m);
    case kMsgScaledImu:
    case kMsgScaledImu2:
    case kMsgScaledImu3: return decode_scaled(p, m);
    case kMsgRawImu:
      if (options.raw_imu == RawImuUnits::counts) return DecodeError::unsupported_message;
      return decode_raw_ardupilot(p, m);
    default: return DecodeError::unsupported_message;
  }
}

std::string describe_frame(std::span<const std::uint8_t> frame) {
  const auto header = read_header(frame);
  if (!header) return "not MAVLink";
  const auto name = message_name(header->msgid);
  return "MAVLink " + std::to_string(header->version) + " " + (name.empty() ? std::string("message") : std::string(name)) +
         " (" + std::to_string(header->msgid) + ")";
}

}  // namespace imud::drivers::mavlink
