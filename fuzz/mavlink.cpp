// MAVLink v2: the whole serial path on the input as a byte stream, and the pure decoder on the input
// as one frame.

#include "serial_stream.hpp"

#include "imud/drivers/mavlink/decoder.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imud;
  const auto bytes = fuzz::bytes_of(data, size);
  fuzz::run_serial_stream(drivers::Protocol::mavlink, {}, bytes);

  const auto message = drivers::mavlink::decode(bytes);
  if (message) {
    fuzz::require(!message->gyro_valid || message->gyro_rad_s.allFinite());
    fuzz::require(!message->accel_valid || message->accel_m_s2.allFinite());
    fuzz::require(!message->mag_uT || message->mag_uT->allFinite());
  }
  return 0;
}
