// The HID report descriptor parser on descriptors written item by item from HID 1.11 section 6.2.2;
// every expected offset and value below is worked out from that text, not taken from the parser.

#include "descriptor_builder.hpp"

#include "imud/drivers/hid/report_descriptor.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace imud::drivers::hid {
namespace {

using testing::DescriptorBuilder;
using testing::kConstant;
using testing::kData;
using testing::kVariable;

std::vector<std::uint8_t> gyrometer_descriptor() {
  DescriptorBuilder b;
  b.usage_page(0x20).usage(0x76).collection(0x01);  // Sensors, Gyrometer 3D, Application
  b.usage(0x0457).usage(0x0458).usage(0x0459);
  b.logical_min(-32767).logical_max(32767).report_size(16).report_count(3);
  b.unit(0xF012, 2).unit_exponent(0x0E);  // rad/s, 10^-2
  b.input(kData | kVariable);
  b.end_collection();
  return b.bytes;
}

TEST(ReportDescriptor, BuilderWritesTheItemsTheSpecSpells) {
  const auto d = gyrometer_descriptor();
  // Usage Page (Sensors) 05 20, Usage (Gyrometer 3D) 09 76, Collection (Application) A1 01,
  // Usage (Angular Velocity X) 0A 57 04.
  const std::vector<std::uint8_t> opening{0x05, 0x20, 0x09, 0x76, 0xA1, 0x01, 0x0A, 0x57, 0x04};
  ASSERT_GE(d.size(), opening.size());
  EXPECT_EQ(std::vector<std::uint8_t>(d.begin(), d.begin() + 9), opening);
  // Unit is tag 6, type global, 2 bytes: 0x66 then 12 F0 (the sensor table's "0x12F0").
  bool found_unit = false;
  for (std::size_t i = 0; i + 2 < d.size(); ++i)
    if (d[i] == 0x66 && d[i + 1] == 0x12 && d[i + 2] == 0xF0) found_unit = true;
  EXPECT_TRUE(found_unit);
  EXPECT_EQ(d.back(), 0xC0);  // End Collection
}

TEST(ReportDescriptor, GyrometerWithNegativeUnitExponent) {
  const auto d = parse_report_descriptor(gyrometer_descriptor());
  EXPECT_FALSE(d.uses_report_ids);
  ASSERT_EQ(d.fields.size(), 1U);
  const auto& f = d.fields[0];
  EXPECT_EQ(f.type, ReportType::input);
  EXPECT_EQ(f.report_id, 0);
  EXPECT_EQ(f.bit_offset, 0U);
  EXPECT_EQ(f.bit_size, 16U);
  EXPECT_EQ(f.count, 3U);
  EXPECT_TRUE(f.is_variable());
  EXPECT_FALSE(f.is_constant());
  EXPECT_TRUE(f.is_signed());
  EXPECT_EQ(f.logical_min, -32767);
  EXPECT_EQ(f.logical_max, 32767);
  EXPECT_EQ(f.unit, 0xF012U);
  EXPECT_EQ(f.unit_exponent, -2);
  EXPECT_EQ(f.usage_of(0), 0x200457U);
  EXPECT_EQ(f.usage_of(1), 0x200458U);
  EXPECT_EQ(f.usage_of(2), 0x200459U);
  ASSERT_EQ(f.collection_usages.size(), 1U);
  EXPECT_EQ(f.collection_usages[0], 0x200076U);
  ASSERT_EQ(d.collections.size(), 1U);
  EXPECT_EQ(d.collections[0].kind, 1);
  EXPECT_EQ(d.report_size_bytes(ReportType::input, 0), 6U);  // 3 × 16 bits, no id byte
  EXPECT_EQ(d.report_size_bytes(ReportType::feature, 0), 0U);
  EXPECT_TRUE(d.warnings.empty());
}

TEST(ReportDescriptor, SeveralReportIdsKeepTheirOwnOffsets) {
  DescriptorBuilder b;
  b.usage_page(0x20).usage(0x01).collection(0x01);
  b.report_id(1);
  b.logical_min(0).logical_max(255).report_size(8).report_count(1).input(kConstant);  // bits 0–7
  b.usage(0x0457).usage(0x0458).report_size(16).report_count(2).input(kData | kVariable);  // bits 8–39
  b.report_id(2);
  b.usage(0x0453).report_size(8).report_count(3).input(kData | kVariable);  // report 2, bits 0–23
  b.usage(0x0316).report_size(8).report_count(1).feature(kData | kVariable);  // feature 2, bit 0
  b.report_id(1);
  b.usage(0x0459).report_size(16).report_count(1).input(kData | kVariable);  // report 1 again: bits 40–55
  b.end_collection();
  const auto d = parse_report_descriptor(b.bytes);
  EXPECT_TRUE(d.uses_report_ids);
  ASSERT_EQ(d.fields.size(), 5U);
  EXPECT_EQ(d.fields[0].report_id, 1);
  EXPECT_EQ(d.fields[0].bit_offset, 0U);
  EXPECT_TRUE(d.fields[0].is_constant());
  EXPECT_EQ(d.fields[1].bit_offset, 8U);
  EXPECT_EQ(d.fields[2].report_id, 2);
  EXPECT_EQ(d.fields[2].bit_offset, 0U);
  EXPECT_EQ(d.fields[3].type, ReportType::feature);
  EXPECT_EQ(d.fields[3].bit_offset, 0U);
  EXPECT_EQ(d.fields[4].report_id, 1);
  EXPECT_EQ(d.fields[4].bit_offset, 40U);
  EXPECT_EQ(d.report_size_bytes(ReportType::input, 1), 1U + 56U / 8U);
  EXPECT_EQ(d.report_size_bytes(ReportType::input, 2), 1U + 3U);
  EXPECT_EQ(d.report_size_bytes(ReportType::feature, 2), 2U);
  EXPECT_EQ(d.report_ids(ReportType::input), (std::vector<std::uint8_t>{1, 2}));
  EXPECT_EQ(d.report_ids(ReportType::feature), (std::vector<std::uint8_t>{2}));
}

TEST(ReportDescriptor, PushAndPopRestoreTheGlobals) {
  DescriptorBuilder b;
  b.usage_page(0x20).logical_min(-100).logical_max(100).report_size(16).report_count(1).unit_exponent(0x0D);
  b.push();
  b.usage_page(0x01).report_size(4).unit_exponent(0x02);
  b.usage(0x30).input(kData | kVariable);
  b.pop();
  b.usage(0x0457).input(kData | kVariable);
  const auto d = parse_report_descriptor(b.bytes);
  ASSERT_EQ(d.fields.size(), 2U);
  EXPECT_EQ(d.fields[0].usage_of(0), 0x010030U);
  EXPECT_EQ(d.fields[0].bit_size, 4U);
  EXPECT_EQ(d.fields[0].unit_exponent, 2);
  EXPECT_EQ(d.fields[1].usage_of(0), 0x200457U);
  EXPECT_EQ(d.fields[1].bit_size, 16U);
  EXPECT_EQ(d.fields[1].unit_exponent, -3);
  EXPECT_EQ(d.fields[1].bit_offset, 4U);  // after the 4-bit field
}

TEST(ReportDescriptor, UsageRangesAndTheLastUsageRepeats) {
  DescriptorBuilder b;
  b.usage_page(0x09).usage_min(1).usage_max(3);  // Buttons 1–3
  b.logical_min(0).logical_max(1).report_size(1).report_count(5).input(kData | kVariable);
  const auto d = parse_report_descriptor(b.bytes);
  ASSERT_EQ(d.fields.size(), 1U);
  const auto& f = d.fields[0];
  EXPECT_EQ(f.usage_count(), 3U);
  EXPECT_EQ(f.usage_of(0), 0x090001U);
  EXPECT_EQ(f.usage_of(2), 0x090003U);
  EXPECT_EQ(f.usage_of(4), 0x090003U);  // HID 1.11 6.2.2.8: the last usage applies to the rest
  EXPECT_FALSE(f.is_signed());
}

TEST(ReportDescriptor, LogicalRangesFollowTheSignOfTheMinimum) {
  DescriptorBuilder b;
  b.raw(1, 0x1, 0x00, 1).raw(1, 0x2, 0xFF, 1);  // min 0, max FF: unsigned 255
  b.report_size(8).report_count(1).usage(0x01).input(kData | kVariable);
  b.raw(1, 0x1, 0x80, 1).raw(1, 0x2, 0x7F, 1);  // min 80 (−128), max 7F (127)
  b.usage(0x02).input(kData | kVariable);
  b.raw(1, 0x1, 0x8001, 2).raw(1, 0x2, 0x7FFF, 2);  // −32767…32767
  b.report_size(16).usage(0x03).input(kData | kVariable);
  b.raw(1, 0x1, 0x00, 1).raw(1, 0x2, 0xFFFFFFFF, 4);  // 0…4294967295, a 32-bit counter
  b.report_size(32).usage(0x04).input(kData | kVariable);
  const auto d = parse_report_descriptor(b.bytes);
  ASSERT_EQ(d.fields.size(), 4U);
  EXPECT_EQ(d.fields[3].logical_max, 4294967295LL);
  EXPECT_FALSE(d.fields[3].is_signed());
  EXPECT_EQ(d.fields[0].logical_min, 0);
  EXPECT_EQ(d.fields[0].logical_max, 255);
  EXPECT_EQ(d.fields[1].logical_min, -128);
  EXPECT_EQ(d.fields[1].logical_max, 127);
  EXPECT_EQ(d.fields[2].logical_min, -32767);
  EXPECT_EQ(d.fields[2].logical_max, 32767);
}

TEST(ReportDescriptor, UnitExponentNibbleAndFullByteForms) {
  auto exponent_of = [](std::uint32_t raw, int size) {
    DescriptorBuilder b;
    b.raw(1, 0x5, raw, size).report_size(8).report_count(1).usage(0x01).input(kData | kVariable);
    return parse_report_descriptor(b.bytes).fields.at(0).unit_exponent;
  };
  EXPECT_EQ(exponent_of(0x0F, 1), -1);  // 4-bit two's complement
  EXPECT_EQ(exponent_of(0x08, 1), -8);
  EXPECT_EQ(exponent_of(0x07, 1), 7);
  EXPECT_EQ(exponent_of(0xFE, 1), -2);  // a full signed byte, as some devices write it
}

TEST(ReportDescriptor, FourByteUsageCarriesItsOwnPage) {
  DescriptorBuilder b;
  b.usage_page(0x01).usage32(0x200457).report_size(16).report_count(1).input(kData | kVariable);
  const auto d = parse_report_descriptor(b.bytes);
  EXPECT_EQ(d.fields.at(0).usage_of(0), 0x200457U);
}

TEST(ReportDescriptor, LongItemsAreSkipped) {
  DescriptorBuilder b;
  b.bytes = {0xFE, 0x02, 0x10, 0xAA, 0xBB};  // long item: 2 data bytes, tag 0x10
  b.report_size(8).report_count(2).usage(0x05).input(kData | kVariable);
  const auto d = parse_report_descriptor(b.bytes);
  ASSERT_EQ(d.fields.size(), 1U);
  EXPECT_EQ(d.report_size_bytes(ReportType::input, 0), 2U);
}

TEST(ReportDescriptor, BrokenDescriptorsNameTheOffendingByte) {
  auto error_offset = [](std::vector<std::uint8_t> bytes) -> long {
    try {
      parse_report_descriptor(bytes);
    } catch (const DescriptorError& e) {
      return static_cast<long>(e.offset());
    }
    return -1;
  };
  EXPECT_EQ(error_offset({0x75, 0x08, 0x26, 0xFF}), 2);          // Logical Max needs 2 bytes, 1 left
  EXPECT_EQ(error_offset({0x85, 0x00}), 0);                      // Report ID 0
  EXPECT_EQ(error_offset({0x05, 0x01, 0xB4}), 2);                // Pop without Push
  EXPECT_EQ(error_offset({0xC0}), 0);                            // End Collection without Collection
  EXPECT_EQ(error_offset({0x75, 0x08, 0x81, 0x02}), 2);          // Input before any Report Count
  EXPECT_EQ(error_offset({0x29, 0x05}), 0);                      // Usage Maximum without Minimum
  EXPECT_EQ(error_offset({0x75, 0x08, 0x96, 0xFF, 0xFF, 0x81, 0x02}), 5);  // 65535 × 8 bits: too large
  EXPECT_EQ(error_offset({0xFE, 0x05, 0x10, 0x01}), 0);          // long item data past the end
}

TEST(ReportDescriptor, UnclosedCollectionIsAWarningNotAnError) {
  DescriptorBuilder b;
  b.usage_page(0x20).usage(0x76).collection(0x01).report_size(8).report_count(1).usage(0x0457).input(kData | kVariable);
  const auto d = parse_report_descriptor(b.bytes);
  EXPECT_EQ(d.fields.size(), 1U);
  ASSERT_EQ(d.warnings.size(), 1U);
  EXPECT_NE(d.warnings[0].find("never closed"), std::string::npos);
}

TEST(ReportDescriptor, GarbageNeverCrashesTheParser) {
  // A fixed linear congruential sequence: reproducible, and run under ASan/UBSan in the sanitizer build.
  std::uint32_t state = 12345;
  int parsed = 0, rejected = 0;
  for (int n = 0; n < 3000; ++n) {
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(n % 80));
    for (auto& byte : bytes) {
      state = state * 1664525U + 1013904223U;
      byte = static_cast<std::uint8_t>(state >> 24);
    }
    try {
      const auto d = parse_report_descriptor(bytes);
      for (const auto& f : d.fields) EXPECT_LE(f.bit_offset + f.bit_size * f.count, kMaxReportBits);
      ++parsed;
    } catch (const DescriptorError&) {
      ++rejected;
    }
  }
  EXPECT_EQ(parsed + rejected, 3000);
  EXPECT_GT(rejected, 0);
}

TEST(ReportField, ReadsSignedTwelveBitValuesAcrossBytes) {
  ReportField f;
  f.bit_offset = 0;
  f.bit_size = 12;
  f.count = 2;
  f.logical_min = -2048;
  f.logical_max = 2047;
  // Element 0 = −5 (0xFFB) in bits 0–11, element 1 = 0x123 in bits 12–23, little-endian bit order:
  // byte 0 = FB, byte 1 = low nibble F (bits 8–11 of element 0), high nibble 3 (bits 0–3 of element 1),
  // byte 2 = 12.
  std::vector<std::uint8_t> payload{0xFB, 0x3F, 0x12};
  EXPECT_EQ(read_field(payload, f, 0), -5);
  EXPECT_EQ(read_field(payload, f, 1), 0x123);
  write_field(payload, f, 1, -1);  // 0xFFF
  EXPECT_EQ(payload, (std::vector<std::uint8_t>{0xFB, 0xFF, 0xFF}));
  EXPECT_EQ(read_field(payload, f, 0), -5);
  EXPECT_EQ(read_field(payload, f, 1), -1);
  f.logical_min = 0;
  EXPECT_EQ(read_field(payload, f, 1), 4095);
}

TEST(ReportField, ThirtyTwoBitUnsignedAtAnOddOffset) {
  ReportField f;
  f.bit_offset = 4;
  f.bit_size = 32;
  f.count = 1;
  std::vector<std::uint8_t> payload(5, 0);
  write_field(payload, f, 0, 0xDEADBEEF);
  // 0xDEADBEEF shifted left by 4 bits: 0xDEADBEEF0, little-endian F0 EE DB EA 0D.
  EXPECT_EQ(payload, (std::vector<std::uint8_t>{0xF0, 0xEE, 0xDB, 0xEA, 0x0D}));
  EXPECT_EQ(read_field(payload, f, 0), 0xDEADBEEFLL);
}

}  // namespace
}  // namespace imud::drivers::hid
