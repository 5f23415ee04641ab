#pragma once
// MAVLink v2 encoder for the simulator as a device: HIGHRES_IMU frames (float fields, so a round
// trip loses only float32 precision). The sample's FLU vectors go out in MAVLink's FRD.

#include "imud/fusion/imu_sample.hpp"

#include <cstdint>
#include <vector>

namespace imud::drivers::mavlink {

struct FrameHeader {
  std::uint8_t seq = 0;
  std::uint8_t sysid = 1;
  std::uint8_t compid = 1;  // MAV_COMP_ID_AUTOPILOT1
};

/// One unsigned v2 HIGHRES_IMU frame: time_usec = timestamp_ns / 1000; fields_updated marks accel,
/// gyro and mag by what the sample has; pressure and temperature are zero; trailing zero bytes of
/// the payload are cut, as MAVLink v2 senders do.
std::vector<std::uint8_t> encode_highres_imu(const fusion::ImuSample& sample, const FrameHeader& header);

}  // namespace imud::drivers::mavlink
