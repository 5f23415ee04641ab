// The daemon's configuration file: parse_config returns a configuration or throws ConfigError
// naming where; no other exception, and the device names it hands out are unique.

#include "fuzz_util.hpp"

#include "config.hpp"

#include <set>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imud;
  daemon::DaemonConfig config;
  try {
    config = daemon::parse_config(fuzz::text_of(data, size), "fuzz.toml");
  } catch (const daemon::ConfigError&) {
    return 0;
  }
  const auto paths = daemon::device_paths(config.devices);
  fuzz::require(paths.size() == config.devices.size());
  fuzz::require(std::set<std::string>(paths.begin(), paths.end()).size() == paths.size());
  fuzz::require(daemon::is_log_level(config.log_level));
  return 0;
}
