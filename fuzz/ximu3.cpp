// x-IMU3, ASCII and binary (one framer tells them apart by the first byte of each message): the
// whole serial path on the input as a byte stream, and the pure decoder on the input as one message.

#include "serial_stream.hpp"

#include "ximu3/decoder.hpp"

#include <cmath>
#include <variant>

namespace {

bool message_is_finite(const imud::drivers::ximu3::Message& message) {
  using namespace imud::drivers::ximu3;
  if (const auto* i = std::get_if<Inertial>(&message)) return i->gyro_rad_s.allFinite() && i->accel_m_s2.allFinite();
  if (const auto* m = std::get_if<Magnetometer>(&message)) return m->field_au.allFinite();
  if (const auto* q = std::get_if<Quaternion>(&message)) {
    for (const double c : q->wxyz)
      if (!std::isfinite(c)) return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imud;
  const auto bytes = fuzz::bytes_of(data, size);
  static const auto with_mag =
      drivers::parse_protocol_options(drivers::parse_device_uri("serial:fuzz?mag_uT_per_unit=1"));
  const bool mag = size > 0 && (data[0] & 0x80) != 0;
  fuzz::run_serial_stream("ximu3", mag ? with_mag : drivers::ProtocolOptions{}, bytes);

  const auto message = drivers::ximu3::decode(bytes);
  if (message) fuzz::require(message_is_finite(*message));
  return 0;
}
