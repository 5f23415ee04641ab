#include "imud/drivers/hid/report_descriptor.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <tuple>
#include <utility>

namespace imud::drivers::hid {

namespace {

// Item types and tags (HID 1.11, 6.2.2.4–6.2.2.8).
constexpr int kTypeMain = 0, kTypeGlobal = 1, kTypeLocal = 2;
constexpr int kMainInput = 0x8, kMainOutput = 0x9, kMainCollection = 0xA, kMainFeature = 0xB, kMainEndCollection = 0xC;
constexpr int kGlobalUsagePage = 0x0, kGlobalLogicalMin = 0x1, kGlobalLogicalMax = 0x2, kGlobalPhysicalMin = 0x3,
              kGlobalPhysicalMax = 0x4, kGlobalUnitExponent = 0x5, kGlobalUnit = 0x6, kGlobalReportSize = 0x7,
              kGlobalReportId = 0x8, kGlobalReportCount = 0x9, kGlobalPush = 0xA, kGlobalPop = 0xB;
constexpr int kLocalUsage = 0x0, kLocalUsageMin = 0x1, kLocalUsageMax = 0x2;
constexpr std::size_t kMaxPushDepth = 32;        // no real device nests more than a few
constexpr std::size_t kMaxCollectionDepth = 64;

struct Globals {
  std::uint16_t usage_page = 0;
  std::uint32_t logical_min_raw = 0, logical_max_raw = 0, physical_min_raw = 0, physical_max_raw = 0;
  std::size_t logical_min_size = 0, logical_max_size = 0, physical_min_size = 0, physical_max_size = 0;
  std::int32_t unit_exponent = 0;
  std::uint32_t unit = 0;
  std::uint32_t report_size = 0;
  std::uint32_t report_count = 0;
  bool have_size = false, have_count = false;
  std::uint8_t report_id = 0;
};

// A local usage as declared: 4-byte items carry their page, shorter ones take the page current at the
// main item (the kernel's reading of 6.2.2.8, which also covers a Usage Page placed after the usages).
struct LocalUsage {
  std::uint32_t value = 0;
  bool has_page = false;
};

struct Locals {
  std::vector<std::pair<LocalUsage, LocalUsage>> ranges;  // first == last for a plain Usage
  std::optional<LocalUsage> pending_min;
  void clear() {
    ranges.clear();
    pending_min.reset();
  }
};

std::string hex_byte(std::uint8_t b) {
  constexpr char kDigits[] = "0123456789abcdef";
  return std::string("0x") + kDigits[b >> 4] + kDigits[b & 0xF];
}

std::uint32_t unsigned_data(std::span<const std::uint8_t> data) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < data.size(); ++i) v |= static_cast<std::uint32_t>(data[i]) << (8 * i);
  return v;
}

std::int32_t sign_extend(std::uint32_t raw, std::size_t bytes) {
  if (bytes == 0) return 0;
  if (bytes >= 4) return static_cast<std::int32_t>(raw);
  const std::uint32_t sign = 1U << (8 * bytes - 1);
  return static_cast<std::int32_t>((raw ^ sign) - sign);
}

// A minimum below zero makes the pair signed; otherwise a maximum like 0xFF in one byte means 255,
// not −1 (as devices write it and the kernel reads it).
std::pair<std::int64_t, std::int64_t> range_of(std::uint32_t min_raw, std::size_t min_size, std::uint32_t max_raw,
                                               std::size_t max_size) {
  const std::int64_t min = sign_extend(min_raw, min_size);
  const std::int64_t max = min < 0 ? sign_extend(max_raw, max_size) : static_cast<std::int64_t>(max_raw);
  return {min, max};
}

std::uint32_t with_page(const LocalUsage& u, std::uint16_t page) {
  return u.has_page ? u.value : (static_cast<std::uint32_t>(page) << 16) | (u.value & 0xFFFF);
}

}  // namespace

DescriptorError::DescriptorError(std::size_t offset, const std::string& what)
    : std::runtime_error("report descriptor byte " + std::to_string(offset) + ": " + what), offset_(offset) {}

std::string_view to_string(ReportType type) {
  switch (type) {
    case ReportType::input: return "input";
    case ReportType::output: return "output";
    case ReportType::feature: return "feature";
  }
  return "?";
}

std::uint32_t ReportField::usage_count() const {
  std::uint32_t n = 0;
  for (const auto& r : usages) n += r.last - r.first + 1;
  return n;
}

std::uint32_t ReportField::usage_of(std::uint32_t index) const {
  if (usages.empty()) return 0;
  for (const auto& r : usages) {
    const std::uint32_t span = r.last - r.first + 1;
    if (index < span) return r.first + index;
    index -= span;
  }
  return usages.back().last;
}

bool ReportField::in_collection(std::uint32_t usage) const {
  return std::find(collection_usages.begin(), collection_usages.end(), usage) != collection_usages.end();
}

std::size_t ReportDescriptor::report_size_bytes(ReportType type, std::uint8_t report_id) const {
  std::uint32_t bits = 0;
  bool found = false;
  for (const auto& f : fields) {
    if (f.type != type || f.report_id != report_id) continue;
    found = true;
    bits = std::max(bits, f.bit_offset + f.bit_size * f.count);
  }
  if (!found) return 0;
  return (bits + 7) / 8 + (uses_report_ids ? 1 : 0);
}

std::vector<std::uint8_t> ReportDescriptor::report_ids(ReportType type) const {
  std::vector<std::uint8_t> ids;
  for (const auto& f : fields)
    if (f.type == type && std::find(ids.begin(), ids.end(), f.report_id) == ids.end()) ids.push_back(f.report_id);
  std::sort(ids.begin(), ids.end());
  return ids;
}

ReportDescriptor parse_report_descriptor(std::span<const std::uint8_t> bytes) {
  ReportDescriptor out;
  Globals g;
  std::vector<Globals> stack;
  Locals locals;
  std::vector<int> open_collections;
  std::map<std::pair<ReportType, std::uint8_t>, std::uint32_t> next_bit;  // running offset per report

  std::size_t at = 0;
  while (at < bytes.size()) {
    const std::size_t item_offset = at;
    const std::uint8_t prefix = bytes[at++];
    if (prefix == 0xFE) {  // long item (6.2.2.3): none are defined, skip it whole
      if (at + 2 > bytes.size()) throw DescriptorError(item_offset, "long item header runs past the end");
      const std::size_t size = bytes[at];
      at += 2;
      if (at + size > bytes.size()) throw DescriptorError(item_offset, "long item data runs past the end");
      at += size;
      continue;
    }
    const std::size_t size = (prefix & 3) == 3 ? 4 : (prefix & 3);
    const int type = (prefix >> 2) & 3;
    const int tag = (prefix >> 4) & 0xF;
    if (at + size > bytes.size())
      throw DescriptorError(item_offset, "item " + hex_byte(prefix) + " needs " + std::to_string(size) +
                                             " data bytes, the descriptor ends first");
    const auto data = bytes.subspan(at, size);
    at += size;
    const std::uint32_t udata = unsigned_data(data);

    if (type == kTypeMain) {
      if (tag == kMainInput || tag == kMainOutput || tag == kMainFeature) {
        if (!g.have_size || !g.have_count)
          throw DescriptorError(item_offset, "main item before any Report Size and Report Count");
        ReportField f;
        f.type = tag == kMainInput ? ReportType::input : tag == kMainOutput ? ReportType::output : ReportType::feature;
        f.report_id = g.report_id;
        f.bit_size = g.report_size;
        f.count = g.report_count;
        f.flags = udata;
        std::tie(f.logical_min, f.logical_max) =
            range_of(g.logical_min_raw, g.logical_min_size, g.logical_max_raw, g.logical_max_size);
        std::tie(f.physical_min, f.physical_max) =
            range_of(g.physical_min_raw, g.physical_min_size, g.physical_max_raw, g.physical_max_size);
        f.unit = g.unit;
        f.unit_exponent = g.unit_exponent;
        for (const auto& [first, last] : locals.ranges) {
          const std::uint32_t a = with_page(first, g.usage_page), b = with_page(last, g.usage_page);
          if (b < a) throw DescriptorError(item_offset, "Usage Maximum below Usage Minimum");
          f.usages.push_back({a, b});
        }
        for (const int c : open_collections) f.collection_usages.push_back(out.collections[static_cast<std::size_t>(c)].usage);
        f.descriptor_offset = item_offset;
        auto& bit = next_bit[{f.type, f.report_id}];
        f.bit_offset = bit;
        const std::uint64_t end = static_cast<std::uint64_t>(bit) + static_cast<std::uint64_t>(f.bit_size) * f.count;
        if (end > kMaxReportBits)
          throw DescriptorError(item_offset, std::string(to_string(f.type)) + " report " + std::to_string(f.report_id) +
                                                 " grows past " + std::to_string(kMaxReportBits / 8) + " bytes");
        bit = static_cast<std::uint32_t>(end);
        if (f.bit_size * f.count > 0) out.fields.push_back(std::move(f));
      } else if (tag == kMainCollection) {
        if (open_collections.size() >= kMaxCollectionDepth)
          throw DescriptorError(item_offset, "collections nested deeper than " + std::to_string(kMaxCollectionDepth));
        Collection c;
        c.kind = static_cast<std::uint8_t>(udata);
        if (!locals.ranges.empty()) c.usage = with_page(locals.ranges.front().first, g.usage_page);
        c.parent = open_collections.empty() ? -1 : open_collections.back();
        out.collections.push_back(c);
        open_collections.push_back(static_cast<int>(out.collections.size() - 1));
      } else if (tag == kMainEndCollection) {
        if (open_collections.empty()) throw DescriptorError(item_offset, "End Collection without a Collection");
        open_collections.pop_back();
      } else {
        out.warnings.push_back("byte " + std::to_string(item_offset) + ": unknown main item tag " + std::to_string(tag) +
                               ", ignored");
      }
      locals.clear();  // locals apply to one main item only (6.2.2.8)
      continue;
    }

    if (type == kTypeGlobal) {
      switch (tag) {
        case kGlobalUsagePage: g.usage_page = static_cast<std::uint16_t>(udata); break;
        case kGlobalLogicalMin: g.logical_min_raw = udata; g.logical_min_size = size; break;
        case kGlobalLogicalMax: g.logical_max_raw = udata; g.logical_max_size = size; break;
        case kGlobalPhysicalMin: g.physical_min_raw = udata; g.physical_min_size = size; break;
        case kGlobalPhysicalMax: g.physical_max_raw = udata; g.physical_max_size = size; break;
        case kGlobalUnitExponent:
          // Defined as a 4-bit two's-complement nibble (0x8–0xF: −8…−1); some devices write a
          // full signed byte instead. A value that fits in the nibble is read as a nibble.
          g.unit_exponent = (udata >> 4) == 0 ? ((udata & 0x8) ? static_cast<std::int32_t>(udata) - 16
                                                               : static_cast<std::int32_t>(udata))
                                              : sign_extend(udata, size);
          break;
        case kGlobalUnit: g.unit = udata; break;
        case kGlobalReportSize:
          if (udata > 256) throw DescriptorError(item_offset, "Report Size " + std::to_string(udata) + " is over 256 bits");
          g.report_size = udata;
          g.have_size = true;
          break;
        case kGlobalReportId:
          if (udata == 0 || udata > 255)
            throw DescriptorError(item_offset, "Report ID " + std::to_string(udata) + " (must be 1…255)");
          g.report_id = static_cast<std::uint8_t>(udata);
          out.uses_report_ids = true;
          break;
        case kGlobalReportCount:
          if (udata > kMaxReportBits)
            throw DescriptorError(item_offset, "Report Count " + std::to_string(udata) + " is implausibly large");
          g.report_count = udata;
          g.have_count = true;
          break;
        case kGlobalPush:
          if (stack.size() >= kMaxPushDepth) throw DescriptorError(item_offset, "Push nested too deep");
          stack.push_back(g);
          break;
        case kGlobalPop:
          if (stack.empty()) throw DescriptorError(item_offset, "Pop without Push");
          g = stack.back();
          stack.pop_back();
          break;
        default:
          out.warnings.push_back("byte " + std::to_string(item_offset) + ": unknown global item tag " +
                                 std::to_string(tag) + ", ignored");
      }
      continue;
    }

    if (type == kTypeLocal) {
      const LocalUsage u{udata, size == 4};
      switch (tag) {
        case kLocalUsage: locals.ranges.emplace_back(u, u); break;
        case kLocalUsageMin: locals.pending_min = u; break;
        case kLocalUsageMax:
          if (!locals.pending_min) throw DescriptorError(item_offset, "Usage Maximum without Usage Minimum");
          locals.ranges.emplace_back(*locals.pending_min, u);
          locals.pending_min.reset();
          break;
        default: break;  // designators, strings and delimiters carry nothing a decoder needs
      }
      continue;
    }
    out.warnings.push_back("byte " + std::to_string(item_offset) + ": reserved item type, ignored");
  }
  if (!open_collections.empty())
    out.warnings.push_back(std::to_string(open_collections.size()) + " collection(s) never closed");
  if (!stack.empty()) out.warnings.push_back(std::to_string(stack.size()) + " Push(es) never popped");
  return out;
}

std::int64_t read_field(std::span<const std::uint8_t> payload, const ReportField& field, std::uint32_t index) {
  const std::uint32_t width = std::min<std::uint32_t>(field.bit_size, 64);
  const std::uint64_t first = static_cast<std::uint64_t>(field.bit_offset) + static_cast<std::uint64_t>(index) * field.bit_size;
  std::uint64_t raw = 0;
  // Byte-wise: fields start anywhere, bits are little-endian within and across bytes (6.2.2.7).
  std::uint32_t done = 0;
  while (done < width) {
    const std::uint64_t bit = first + done;
    const std::size_t byte = static_cast<std::size_t>(bit / 8);
    const std::uint32_t shift = static_cast<std::uint32_t>(bit % 8);
    const std::uint32_t take = std::min<std::uint32_t>(8 - shift, width - done);
    const std::uint64_t part = byte < payload.size() ? (payload[byte] >> shift) & ((1U << take) - 1) : 0;
    raw |= part << done;
    done += take;
  }
  if (field.is_signed() && width < 64) {
    const std::uint64_t sign = 1ULL << (width - 1);
    return static_cast<std::int64_t>((raw ^ sign) - sign);
  }
  return static_cast<std::int64_t>(raw);
}

void write_field(std::span<std::uint8_t> payload, const ReportField& field, std::uint32_t index, std::int64_t value) {
  const std::uint32_t width = std::min<std::uint32_t>(field.bit_size, 64);
  const std::uint64_t first = static_cast<std::uint64_t>(field.bit_offset) + static_cast<std::uint64_t>(index) * field.bit_size;
  const auto raw = static_cast<std::uint64_t>(value);
  std::uint32_t done = 0;
  while (done < width) {
    const std::uint64_t bit = first + done;
    const std::size_t byte = static_cast<std::size_t>(bit / 8);
    const std::uint32_t shift = static_cast<std::uint32_t>(bit % 8);
    const std::uint32_t take = std::min<std::uint32_t>(8 - shift, width - done);
    const auto mask = static_cast<std::uint8_t>(((1U << take) - 1) << shift);
    if (byte < payload.size())
      payload[byte] = static_cast<std::uint8_t>((payload[byte] & ~mask) | ((static_cast<std::uint32_t>(raw >> done) << shift) & mask));
    done += take;
  }
}

}  // namespace imud::drivers::hid
