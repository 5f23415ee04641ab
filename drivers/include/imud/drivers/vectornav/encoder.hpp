#pragma once
// VectorNav $VNYMR encoder for the simulator as a device: yaw, pitch, roll (integrated from the
// rates, SimAttitude), magnetic field (gauss), acceleration (m/s²) and angular rate (rad/s) in the
// sensor's x forward, y right, z down frame against NED, with the 8-bit XOR checksum, CR LF.

#include "imud/drivers/sim_attitude.hpp"
#include "imud/fusion/imu_sample.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace imud::drivers::vectornav {

class YmrEncoder {
 public:
  void encode(const fusion::ImuSample& sample, std::vector<std::uint8_t>& out);

 private:
  SimAttitude attitude_;
};

/// "$" + body + "*XX\r\n" with the XOR of `body`.
std::string with_checksum(const std::string& body);

}  // namespace imud::drivers::vectornav
