#include "witmotion/assembler.hpp"

#include <type_traits>

namespace imud::drivers::witmotion {

namespace {

unsigned type_bit(const Message& m) {
  const auto type = std::visit(
      [](const auto& v) -> FrameType {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, ChipTime>) return FrameType::chip_time;
        if constexpr (std::is_same_v<T, Accel>) return FrameType::accel;
        if constexpr (std::is_same_v<T, Gyro>) return FrameType::gyro;
        if constexpr (std::is_same_v<T, Angle>) return FrameType::angle;
        if constexpr (std::is_same_v<T, Mag>) return FrameType::mag;
        if constexpr (std::is_same_v<T, Combined>) return FrameType::gyro;  // not grouped (add())
        return FrameType::quaternion;
      },
      m);
  return 1U << (static_cast<unsigned>(type) - 0x50U);
}

}  // namespace

void WitmotionAssembler::reset() {
  seen_mask_ = expected_mask_ = 0;
  accel_m_s2_.reset();
  gyro_rad_s_.reset();
  mag_uT_.reset();
  reply_mag_uT_.reset();
}

std::optional<fusion::ImuSample> WitmotionAssembler::close_group() {
  std::optional<fusion::ImuSample> out;
  if (gyro_rad_s_) {
    fusion::ImuSample s;
    s.timestamp_ns = gyro_host_ns_;
    s.host_receive_ns = gyro_host_ns_;
    s.gyro_rad_s = *gyro_rad_s_;
    s.accel_m_s2 = accel_m_s2_;
    s.mag_uT = mag_uT_;
    out = s;
  } else if (seen_mask_ != 0) {
    ++groups_without_gyro_;
  }
  expected_mask_ = seen_mask_;
  seen_mask_ = 0;
  accel_m_s2_.reset();
  gyro_rad_s_.reset();
  mag_uT_.reset();
  return out;
}

std::optional<fusion::ImuSample> WitmotionAssembler::add(const Message& message, std::int64_t host_receive_ns) {
  // The Bluetooth family: a 0x61 packet is a whole sample; register replies come when asked for,
  // between packets, so the latest magnetometer reply goes with the next sample (once).
  if (const auto* c = std::get_if<Combined>(&message)) {
    fusion::ImuSample s;
    s.timestamp_ns = host_receive_ns;
    s.host_receive_ns = host_receive_ns;
    s.gyro_rad_s = c->gyro_rad_s;
    s.accel_m_s2 = c->accel_m_s2;
    s.mag_uT = reply_mag_uT_;
    reply_mag_uT_.reset();
    return s;
  }
  if (const auto* m = std::get_if<Mag>(&message); m && m->register_reply) {
    reply_mag_uT_ = m->mag_uT;
    return std::nullopt;
  }
  std::optional<fusion::ImuSample> out;
  const unsigned bit = type_bit(message);
  if (seen_mask_ & bit) out = close_group();  // the next group has started
  seen_mask_ |= bit;
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, Accel>) accel_m_s2_ = v.accel_m_s2;
        if constexpr (std::is_same_v<T, Gyro>) {
          gyro_rad_s_ = v.gyro_rad_s;
          gyro_host_ns_ = host_receive_ns;
        }
        if constexpr (std::is_same_v<T, Mag>) mag_uT_ = v.mag_uT;
        if constexpr (std::is_same_v<T, Quaternion>) device_quaternion_ = v;
      },
      message);
  if (!out && expected_mask_ != 0 && seen_mask_ == expected_mask_) out = close_group();
  return out;
}

}  // namespace imud::drivers::witmotion
