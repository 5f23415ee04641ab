#include "imud/sim/builtin_scenarios.hpp"

#include <array>
#include <utility>

namespace imud::sim {

namespace {

constexpr std::string_view kAtRest = R"(
[body]
mass = 0.05
inertia = [1e-5, 1e-5, 1e-5]
pivot = true
[run]
duration = "forever"
)";

// sin(10°) = 0.17364817766693033, cos(10°) = 0.984807753012208: 20° about x.
constexpr std::string_view kTurntable = R"(
[body]
mass = 0.05
inertia = [1e-5, 1e-5, 1e-5]          # isotropic: ω stays exactly on the turntable axis
orientation = [0.984807753012208, 0.17364817766693033, 0.0, 0.0]
angular_velocity = [0.0, 0.0, 0.7853981633974483]   # 45 °/s about world z
pivot = true
[run]
duration = "forever"
)";

// Growth rate of the unstable mode: ω₂ √((I₂−I₁)(I₃−I₂)/(I₁I₃)) = 3 · √(1/3) ≈ 1.7 /s, so from a 2 %
// perturbation the body flips about every 2-3 s, and keeps doing so (torque-free, energy conserved).
constexpr std::string_view kTumbling = R"(
[body]
mass = 0.2
inertia = [1e-3, 2e-3, 3e-3]
angular_velocity = [0.06, 3.0, 0.02]
pivot = true
[run]
duration = "forever"
)";

// Spring: natural frequency √(k/I) ≈ 0.5 Hz; damping ratio ≈ 0.3. Torque amplitudes give roughly
// ±20° of wobble; incommensurate frequencies so the motion never repeats exactly.
constexpr std::string_view kWobble = R"(
[body]
mass = 0.2
inertia = [2e-3, 3e-3, 4e-3]
pivot = true
[spring]
stiffness = 0.03
damping = 0.006
[[torque]]
vector = [0.010, 0.0, 0.0]
frequency = 0.7
[[torque]]
vector = [0.0, 0.008, 0.0]
frequency = 1.1
phase = 40.0
[[torque]]
vector = [0.0, 0.0, 0.012]
frequency = 0.43
phase = 100.0
[run]
duration = "forever"
)";

constexpr std::array<std::pair<std::string_view, std::string_view>, 4> kBuiltins{{
    {"at-rest", kAtRest},
    {"turntable", kTurntable},
    {"tumbling", kTumbling},
    {"wobble", kWobble},
}};

}  // namespace

std::vector<std::string> builtin_scenario_names() {
  std::vector<std::string> names;
  for (const auto& [name, text] : kBuiltins) names.emplace_back(name);
  return names;
}

std::optional<std::string_view> builtin_scenario_toml(std::string_view name) {
  for (const auto& [n, text] : kBuiltins)
    if (n == name) return text;
  return std::nullopt;
}

Scenario builtin_scenario(std::string_view name) {
  const auto text = builtin_scenario_toml(name);
  if (!text) {
    std::string list;
    for (const auto& n : builtin_scenario_names()) list += (list.empty() ? "" : ", ") + n;
    throw ScenarioError("no built-in scenario '" + std::string(name) + "' (built-ins: " + list + ")");
  }
  Scenario sc = parse_scenario(*text, "builtin:" + std::string(name));
  sc.name = std::string(name);
  return sc;
}

Scenario load_scenario(const std::string& name_or_path) {
  if (builtin_scenario_toml(name_or_path)) return builtin_scenario(name_or_path);
  return load_scenario_file(name_or_path);
}

}  // namespace imud::sim
