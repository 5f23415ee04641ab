#pragma once
// HID report descriptors (Device Class Definition for HID 1.11, section 6.2.2): the item stream a
// device uses to say where each value sits in its reports. The parser turns it into a flat list of
// fields with their report type, report id, bit position, size, count, usages, logical range, unit
// and unit exponent, so decoders find values by meaning, never by a fixed offset.

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace imud::drivers::hid {

/// A descriptor that cannot be parsed; what() names the byte offset of the offending item.
class DescriptorError : public std::runtime_error {
 public:
  DescriptorError(std::size_t offset, const std::string& what);
  std::size_t offset() const { return offset_; }

 private:
  std::size_t offset_;
};

enum class ReportType : std::uint8_t { input, output, feature };
std::string_view to_string(ReportType type);

/// A 32-bit extended usage: page in the high 16 bits, id in the low 16 bits.
constexpr std::uint16_t usage_page_of(std::uint32_t usage) { return static_cast<std::uint16_t>(usage >> 16); }
constexpr std::uint16_t usage_id_of(std::uint32_t usage) { return static_cast<std::uint16_t>(usage & 0xFFFF); }

struct UsageRange {
  std::uint32_t first = 0;
  std::uint32_t last = 0;  // == first for a single Usage item
};

/// Main-item data bits (HID 1.11, 6.2.2.5).
inline constexpr std::uint32_t kFlagConstant = 1U << 0;
inline constexpr std::uint32_t kFlagVariable = 1U << 1;
inline constexpr std::uint32_t kFlagRelative = 1U << 2;

struct ReportField {
  ReportType type = ReportType::input;
  std::uint8_t report_id = 0;      // 0 when the descriptor declares no report ids
  std::uint32_t bit_offset = 0;    // first bit, counted from the byte after the report-id byte
  std::uint32_t bit_size = 0;      // Report Size: bits per element
  std::uint32_t count = 0;         // Report Count: elements
  std::uint32_t flags = 0;         // main-item data (kFlag*)
  // 64-bit so that an unsigned 32-bit maximum (a timestamp's 0xFFFFFFFF) keeps its value.
  std::int64_t logical_min = 0;
  std::int64_t logical_max = 0;
  std::int64_t physical_min = 0;
  std::int64_t physical_max = 0;
  std::uint32_t unit = 0;          // Unit item data as a little-endian number
  std::int32_t unit_exponent = 0;  // already sign-extended from its 4-bit form
  std::vector<UsageRange> usages;  // in declaration order
  std::vector<std::uint32_t> collection_usages;  // enclosing collections, outermost first
  std::size_t descriptor_offset = 0;             // where the main item sits, for error messages

  bool is_constant() const { return (flags & kFlagConstant) != 0; }
  bool is_variable() const { return (flags & kFlagVariable) != 0; }
  /// Values are two's complement when the logical range reaches below zero (HID 1.11, 6.2.2.7).
  bool is_signed() const { return logical_min < 0; }
  /// The usage of element `index` of a variable field: usages are assigned in order and the last one
  /// repeats for the remaining elements (HID 1.11, 6.2.2.8). 0 when the field has none.
  std::uint32_t usage_of(std::uint32_t index) const;
  /// Number of distinct usages the field lists.
  std::uint32_t usage_count() const;
  bool in_collection(std::uint32_t usage) const;
};

struct Collection {
  std::uint32_t usage = 0;
  std::uint8_t kind = 0;  // 0 physical, 1 application, 2 logical, 3 report, 4 named array, …
  int parent = -1;        // index into ReportDescriptor::collections
};

struct ReportDescriptor {
  std::vector<ReportField> fields;  // in descriptor order
  std::vector<Collection> collections;
  bool uses_report_ids = false;
  /// Problems the parser tolerated (as the kernel does), shown by `imuctl hid describe`.
  std::vector<std::string> warnings;

  /// Length in bytes of a report of this type and id, counting the report-id byte when the
  /// descriptor uses ids; 0 when no such report is declared.
  std::size_t report_size_bytes(ReportType type, std::uint8_t report_id) const;
  /// The report ids declared for a type, ascending (a single 0 without report ids).
  std::vector<std::uint8_t> report_ids(ReportType type) const;
};

/// Parses a whole descriptor. Throws DescriptorError for an item that runs past the end, a report id
/// of 0, a Pop without Push, an End Collection without a Collection, a report larger than
/// kMaxReportBits, or a main item before any Report Size / Report Count.
ReportDescriptor parse_report_descriptor(std::span<const std::uint8_t> bytes);

/// Reports longer than this are refused (hidraw's own limit is 16 KiB per report).
inline constexpr std::uint32_t kMaxReportBits = 16384 * 8;

/// Element `index` of `field` from `payload` (the report without its report-id byte), sign-extended
/// when the field is signed. The caller has checked the payload length against report_size_bytes;
/// fields wider than 64 bits return only their low 64.
std::int64_t read_field(std::span<const std::uint8_t> payload, const ReportField& field, std::uint32_t index);

/// Writes element `index` of `field` into `payload` (for feature reports sent back to a device).
void write_field(std::span<std::uint8_t> payload, const ReportField& field, std::uint32_t index, std::int64_t value);

}  // namespace imud::drivers::hid
