#pragma once
// WitMotion standard protocol encoder, for the simulator as a device: the inverse of decode() with
// the same ranges. Values beyond the range saturate, as on the device.

#include "witmotion/decoder.hpp"
#include "imud/fusion/imu_sample.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace imud::drivers::witmotion {

/// 0x55, type, four int16 words, checksum.
std::array<std::uint8_t, kFrameSize> encode_frame(FrameType type, const std::array<std::int16_t, 4>& words);

/// Appends, in the device's register order, an accel frame (temperature word 0; only when the
/// sample has accel), a gyro frame and a magnetometer frame (only when the sample has mag and
/// options.mag_uT_per_count is set).
void encode_sample(const fusion::ImuSample& sample, const DecodeOptions& options, std::vector<std::uint8_t>& out);

}  // namespace imud::drivers::witmotion
