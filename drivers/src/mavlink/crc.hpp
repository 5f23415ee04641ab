#pragma once
// CRC-16/MCRF4XX (MAVLink's "X.25" checksum): poly 0x1021 reflected (0x8408), init 0xFFFF, no final
// XOR. Check value of "123456789" is 0x6F91.

#include <cstdint>
#include <span>

namespace imud::drivers::mavlink {

/// MAVLink's crc_accumulate: one byte into the running CRC.
constexpr std::uint16_t crc_accumulate(std::uint8_t byte, std::uint16_t crc) {
  std::uint8_t tmp = static_cast<std::uint8_t>(byte ^ static_cast<std::uint8_t>(crc & 0xFF));
  tmp = static_cast<std::uint8_t>(tmp ^ static_cast<std::uint8_t>(tmp << 4));
  return static_cast<std::uint16_t>((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4));
}

constexpr std::uint16_t crc16_mcrf4xx(std::span<const std::uint8_t> bytes, std::uint16_t crc = 0xFFFF) {
  for (const auto b : bytes) crc = crc_accumulate(b, crc);
  return crc;
}

}  // namespace imud::drivers::mavlink
