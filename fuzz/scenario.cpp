// Scenario files: parse_scenario accepts a scenario the simulator can run or throws ScenarioError;
// no other exception, and an accepted one keeps the invariants the simulator relies on.

#include "fuzz_util.hpp"

#include "imud/sim/scenario.hpp"

#include <cmath>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imud;
  sim::Scenario scenario;
  try {
    scenario = sim::parse_scenario(fuzz::text_of(data, size), "fuzz.toml");
  } catch (const sim::ScenarioError&) {
    return 0;
  }
  fuzz::require(std::isfinite(scenario.mass_kg) && scenario.mass_kg > 0);
  fuzz::require(scenario.inertia_body_kg_m2.allFinite());
  fuzz::require(std::abs(scenario.q_world_body.norm() - 1.0) < 1e-9);
  fuzz::require(scenario.step_ns > 0);
  fuzz::require(!scenario.duration_ns || *scenario.duration_ns > 0);
  fuzz::require(scenario.position_world_m.allFinite() && scenario.velocity_world_m_s.allFinite() &&
                scenario.omega_world_rad_s.allFinite() && scenario.gravity_world_m_s2.allFinite());
  for (const auto& f : scenario.forces) fuzz::require(!f.duration_ns || *f.duration_ns >= 0);
  return 0;
}
