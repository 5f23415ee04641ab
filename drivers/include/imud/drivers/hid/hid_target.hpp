#pragma once
// Which device a hid: URI means: hid:/dev/hidrawN (that node), hid:VID:PID[:SERIAL] (hex ids; the
// serial may itself contain colons, as a Bluetooth address does), or hid:auto (a device some decoder
// claims). Resolution is a pure function over an enumeration, so it is tested without devices.

#include "imud/drivers/device_uri.hpp"
#include "imud/drivers/hid/hid_device.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace imud::drivers::hid {

struct HidTarget {
  enum class Kind { path, ids, automatic };
  Kind kind = Kind::automatic;
  std::string path;
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
  std::optional<std::string> serial_number;

  /// For log lines: "/dev/hidraw3", "054c:09cc", "054c:09cc:a4:ae:…", "auto".
  std::string text() const;
};

/// Parses the URI's path; throws std::invalid_argument naming the URI and the expected forms.
HidTarget parse_hid_target(const std::string& uri_text, const std::string& path);

/// The devices of `present` the target means, in enumeration order. For ids, interfaces some decoder
/// claims come first (a composite device's other interfaces are usually keyboards or audio).
std::vector<HidDeviceInfo> resolve_target(const HidTarget& target, const std::vector<HidDeviceInfo>& present);

/// The URI that opens this device again after replugging: VID:PID:SERIAL when it has a serial
/// number, else its node.
std::string stable_uri(const HidDeviceInfo& device);

}  // namespace imud::drivers::hid
