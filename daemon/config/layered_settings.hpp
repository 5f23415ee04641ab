#pragma once
// The layered filter's settings as one table: name, unit, range and what each does. The
// configuration file's [device.layered] (config.cpp) and `imuctl fuse --layered.NAME` (cmd_fuse.cpp)
// both read it, so a setting has one name, one unit and one range wherever it is given.
// Names are paths below [device.layered]: "accel_tau_s", "bias.motion_sigma_rad_s" (table
// [device.layered.bias]), "mag.norm_tolerance" ([device.layered.mag]). Units are SI.

#include "imud/fusion/layered_filter.hpp"

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace imud::daemon {

struct LayeredSetting {
  std::string_view name;
  std::string_view unit;  // "s", "rad/s", "rad", "1" (a ratio); empty for an on/off setting
  std::string_view doc;
  // Range of a number: min < value (or min <= value when min_inclusive) and value <= max.
  double min = 0.0;
  bool min_inclusive = false;
  double max = 1e9;
  // Exactly one of these is set: the number or the on/off setting in the parameters.
  double& (*number)(fusion::LayeredParams&) = nullptr;
  bool& (*flag)(fusion::LayeredParams&) = nullptr;
};

std::span<const LayeredSetting> layered_settings();

/// The setting called `name`, or nullptr.
const LayeredSetting* find_layered_setting(std::string_view name);

/// "> 0", ">= 1", "> 0 and <= 1.5708": the range as the error messages and the help say it.
std::string range_text(const LayeredSetting& setting);

/// nullopt when `value` is in the setting's range, else what is wrong ("must be > 0").
std::optional<std::string> range_error(const LayeredSetting& setting, double value);

/// The default as text ("3", "0.00872665", "true").
std::string default_text(const LayeredSetting& setting);

}  // namespace imud::daemon
