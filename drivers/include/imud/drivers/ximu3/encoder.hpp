#pragma once
// x-IMU3 encoder for the simulator as a device: inertial (and magnetometer) messages in the ASCII
// or the binary (byte-stuffed) form, each ending in LF. Timestamps are timestamp_ns / 1000 µs.

#include "imud/fusion/imu_sample.hpp"

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace imud::drivers::ximu3 {

enum class Encoding { ascii, binary };

/// An `I` message, then an `M` message when the sample has mag and mag_uT_per_unit is given.
void encode_sample(const fusion::ImuSample& sample, Encoding encoding, std::optional<double> mag_uT_per_unit,
                   std::vector<std::uint8_t>& out);

/// Appends `message` byte-stuffed (0x0A → 0xDB 0xDC, 0xDB → 0xDB 0xDD) and the final LF.
void append_stuffed(std::span<const std::uint8_t> message, std::vector<std::uint8_t>& out);

}  // namespace imud::drivers::ximu3
