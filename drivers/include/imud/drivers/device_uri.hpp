#pragma once
// Device URIs (docs/design.md): scheme:path?key=value&key=value
//   sim:NAME  sim:FILE.toml  replay:FILE?speed=max&loop=1  serial:/dev/ttyUSB0?baud=115200
//   hid:VID:PID  hid:/dev/hidrawN

#include "imud/formats/valid_range.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace imud::drivers {

/// `speed=` of replay: and sim: devices: from a thousand times slower than recorded (a 1 kHz file at
/// 1 Hz) to a million times faster ("max" for as fast as the clients read).
inline constexpr formats::ValidRange kPlaybackSpeedRange = formats::closed(1e-3, 1e6);

struct DeviceUri {
  std::string text;    // as given
  std::string scheme;  // "sim", "replay", "serial", "hid"
  std::string path;    // everything between the scheme's ':' and '?'
  std::map<std::string, std::string> params;

  std::optional<std::string> param(const std::string& key) const;
  /// Parameter `key` as a number in `range`; nullopt when absent. Throws std::invalid_argument naming
  /// the device, the key, the value and the range when it is not a number or outside the range.
  std::optional<double> number(const std::string& key, const formats::ValidRange& range) const;
  /// The same for a whole number.
  std::optional<std::int64_t> integer(const std::string& key, const formats::ValidRange& range) const;
};

/// Throws std::invalid_argument with a message naming the URI and the problem.
DeviceUri parse_device_uri(std::string_view text);

}  // namespace imud::drivers
