#pragma once
// Scenarios compiled into the library, for `sim:NAME` devices and `imuctl sim NAME`. They are TOML
// text parsed by the same parser as files (so they double as examples), and all run forever.
//
//   at-rest    level and still on a pivot: the accelerometer reads +g up, the gyro only noise
//   turntable  tilted 20° on a pivot, turning 45 °/s about world z
//   tumbling   an asymmetric body spinning near its intermediate axis: it flips every few seconds
//              (Dzhanibekov effect)
//   wobble     a hand-held wobble: sinusoidal torques on three axes against a soft spring

#include "imud/sim/scenario.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace imud::sim {

std::vector<std::string> builtin_scenario_names();
/// The TOML text of a built-in; nullopt for an unknown name.
std::optional<std::string_view> builtin_scenario_toml(std::string_view name);
/// Throws ScenarioError (listing the names) for an unknown name.
Scenario builtin_scenario(std::string_view name);
/// A built-in when `name_or_path` is one's name, else a scenario file.
Scenario load_scenario(const std::string& name_or_path);

}  // namespace imud::sim
