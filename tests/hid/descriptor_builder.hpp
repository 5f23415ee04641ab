#pragma once
// Writes HID report descriptor items by hand, as HID 1.11 section 6.2.2 spells them, for tests:
// prefix byte = tag << 4 | type << 2 | size code, then little-endian data.

#include <cstdint>
#include <vector>

namespace imud::drivers::hid::testing {

class DescriptorBuilder {
 public:
  std::vector<std::uint8_t> bytes;

  // Unsigned data in the fewest bytes (1, 2 or 4) that hold it.
  DescriptorBuilder& item(int type, int tag, std::uint32_t value) {
    const int size = value <= 0xFF ? 1 : value <= 0xFFFF ? 2 : 4;
    return raw(type, tag, value, size);
  }
  // Signed data in the fewest bytes that hold it as two's complement.
  DescriptorBuilder& signed_item(int type, int tag, std::int32_t value) {
    const int size = (value >= -128 && value <= 127) ? 1 : (value >= -32768 && value <= 32767) ? 2 : 4;
    return raw(type, tag, static_cast<std::uint32_t>(value), size);
  }
  DescriptorBuilder& raw(int type, int tag, std::uint32_t value, int size) {
    const int code = size == 4 ? 3 : size;
    bytes.push_back(static_cast<std::uint8_t>((tag << 4) | (type << 2) | code));
    for (int i = 0; i < size; ++i) bytes.push_back(static_cast<std::uint8_t>((value >> (8 * i)) & 0xFF));
    return *this;
  }

  // Main items (type 0).
  DescriptorBuilder& input(std::uint32_t flags) { return item(0, 0x8, flags); }
  DescriptorBuilder& output(std::uint32_t flags) { return item(0, 0x9, flags); }
  DescriptorBuilder& feature(std::uint32_t flags) { return item(0, 0xB, flags); }
  DescriptorBuilder& collection(std::uint32_t kind) { return item(0, 0xA, kind); }
  DescriptorBuilder& end_collection() { return raw(0, 0xC, 0, 0); }
  // Global items (type 1).
  DescriptorBuilder& usage_page(std::uint32_t page) { return item(1, 0x0, page); }
  DescriptorBuilder& logical_min(std::int32_t v) { return signed_item(1, 0x1, v); }
  DescriptorBuilder& logical_max(std::int32_t v) { return signed_item(1, 0x2, v); }
  DescriptorBuilder& unit_exponent(std::uint32_t nibble) { return item(1, 0x5, nibble); }
  DescriptorBuilder& unit(std::uint32_t v, int size) { return raw(1, 0x6, v, size); }
  DescriptorBuilder& report_size(std::uint32_t bits) { return item(1, 0x7, bits); }
  DescriptorBuilder& report_id(std::uint32_t id) { return item(1, 0x8, id); }
  DescriptorBuilder& report_count(std::uint32_t n) { return item(1, 0x9, n); }
  DescriptorBuilder& push() { return raw(1, 0xA, 0, 0); }
  DescriptorBuilder& pop() { return raw(1, 0xB, 0, 0); }
  // Local items (type 2); 16-bit usage ids are written in 2 bytes, as sensor descriptors do.
  DescriptorBuilder& usage(std::uint32_t id) { return raw(2, 0x0, id, id <= 0xFF ? 1 : 2); }
  DescriptorBuilder& usage32(std::uint32_t extended) { return raw(2, 0x0, extended, 4); }
  DescriptorBuilder& usage_min(std::uint32_t id) { return item(2, 0x1, id); }
  DescriptorBuilder& usage_max(std::uint32_t id) { return item(2, 0x2, id); }
};

inline constexpr std::uint32_t kData = 0x00, kConstant = 0x01, kVariable = 0x02;

}  // namespace imud::drivers::hid::testing
