#include "ximu3/assembler.hpp"

namespace imud::drivers::ximu3 {

void Ximu3Assembler::reset() {
  unwrapper_.reset();
  pending_mag_uT_.reset();
}

std::optional<fusion::ImuSample> Ximu3Assembler::add(const Message& message, std::int64_t host_receive_ns) {
  if (const auto* mag = std::get_if<Magnetometer>(&message)) {
    if (options_.mag_uT_per_unit) pending_mag_uT_ = mag->field_au * *options_.mag_uT_per_unit;
    return std::nullopt;
  }
  if (const auto* q = std::get_if<Quaternion>(&message)) {
    device_quaternion_ = *q;
    return std::nullopt;
  }
  const auto& inertial = std::get<Inertial>(message);
  fusion::ImuSample s;
  s.timestamp_ns = unwrapper_.unwrap_ns(inertial.timestamp_us);
  s.host_receive_ns = host_receive_ns;
  s.gyro_rad_s = inertial.gyro_rad_s;
  s.accel_m_s2 = inertial.accel_m_s2;
  s.mag_uT = pending_mag_uT_;
  pending_mag_uT_.reset();
  return s;
}

}  // namespace imud::drivers::ximu3
