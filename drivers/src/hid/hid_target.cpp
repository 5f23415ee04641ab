#include "imud/drivers/hid/hid_target.hpp"

#include "imud/drivers/hid/report_decoder.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <stdexcept>

namespace imud::drivers::hid {

namespace {

std::optional<std::uint16_t> parse_hex16(const std::string& s) {
  if (s.empty() || s.size() > 4) return std::nullopt;
  unsigned v = 0;
  for (const char c : s) {
    if (!std::isxdigit(static_cast<unsigned char>(c))) return std::nullopt;
    v = v * 16 + static_cast<unsigned>(std::isdigit(static_cast<unsigned char>(c)) ? c - '0' : std::tolower(c) - 'a' + 10);
  }
  return static_cast<std::uint16_t>(v);
}

std::string hex4(std::uint16_t v) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%04x", v);
  return buf;
}

bool same_ignoring_case(const std::string& a, const std::string& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

}  // namespace

std::string_view to_string(HidBus bus) {
  switch (bus) {
    case HidBus::unknown: return "unknown";
    case HidBus::usb: return "usb";
    case HidBus::bluetooth: return "bluetooth";
    case HidBus::i2c: return "i2c";
    case HidBus::spi: return "spi";
  }
  return "?";
}

std::string HidTarget::text() const {
  switch (kind) {
    case Kind::path: return path;
    case Kind::automatic: return "auto";
    case Kind::ids: return hex4(vendor_id) + ":" + hex4(product_id) + (serial_number ? ":" + *serial_number : "");
  }
  return "?";
}

HidTarget parse_hid_target(const std::string& uri_text, const std::string& path) {
  HidTarget t;
  if (path == "auto") return t;
  if (path.starts_with("/")) {
    t.kind = HidTarget::Kind::path;
    t.path = path;
    return t;
  }
  const auto first = path.find(':');
  const auto second = first == std::string::npos ? std::string::npos : path.find(':', first + 1);
  const auto vid = parse_hex16(path.substr(0, first));
  const auto pid = first == std::string::npos ? std::nullopt : parse_hex16(path.substr(first + 1, second - first - 1));
  if (!vid || !pid)
    throw std::invalid_argument("device '" + uri_text +
                                "': expected hid:VID:PID[:SERIAL] (hex ids, e.g. hid:054c:09cc), hid:/dev/hidrawN or hid:auto");
  t.kind = HidTarget::Kind::ids;
  t.vendor_id = *vid;
  t.product_id = *pid;
  if (second != std::string::npos) {
    t.serial_number = path.substr(second + 1);
    if (t.serial_number->empty()) throw std::invalid_argument("device '" + uri_text + "': empty serial number after VID:PID:");
  }
  return t;
}

std::vector<HidDeviceInfo> resolve_target(const HidTarget& target, const std::vector<HidDeviceInfo>& present) {
  std::vector<HidDeviceInfo> claimed, others;
  for (const auto& d : present) {
    switch (target.kind) {
      case HidTarget::Kind::path:
        if (d.path == target.path) others.push_back(d);
        break;
      case HidTarget::Kind::automatic:
        if (match_hid_driver(d).driver) claimed.push_back(d);
        break;
      case HidTarget::Kind::ids:
        if (d.vendor_id != target.vendor_id || d.product_id != target.product_id) break;
        if (target.serial_number && !same_ignoring_case(*target.serial_number, d.serial_number)) break;
        (match_hid_driver(d).driver ? claimed : others).push_back(d);
        break;
    }
  }
  claimed.insert(claimed.end(), others.begin(), others.end());
  return claimed;
}

std::string stable_uri(const HidDeviceInfo& d) {
  if (!d.serial_number.empty()) return "hid:" + hex4(d.vendor_id) + ":" + hex4(d.product_id) + ":" + d.serial_number;
  return "hid:" + d.path;
}

}  // namespace imud::drivers::hid
