#pragma once
// Device URIs (DESIGN.md): scheme:path?key=value&key=value
//   sim:NAME  sim:FILE.toml  replay:FILE?speed=max&loop=1  serial:/dev/ttyUSB0?baud=115200
//   hid:VID:PID  hid:/dev/hidrawN

#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace imud::drivers {

struct DeviceUri {
  std::string text;    // as given
  std::string scheme;  // "sim", "replay", "serial", "hid"
  std::string path;    // everything between the scheme's ':' and '?'
  std::map<std::string, std::string> params;

  std::optional<std::string> param(const std::string& key) const;
};

/// Throws std::invalid_argument with a message naming the URI and the problem.
DeviceUri parse_device_uri(std::string_view text);

}  // namespace imud::drivers
