// Filters driven by imud::sim: a rigid body with a simulated IMU (noise, bias, seeds); the truth is
// the integrated body state at each sample instant.
#include "imud/fusion/metrics.hpp"
#include "imud/fusion/tracker.hpp"
#include "imud/sim/builtin_scenarios.hpp"
#include "imud/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace imud::fusion {
namespace {

struct SimRun {
  double rms_inclination_deg = 0.0;
  double rms_heading_deg = 0.0;
  std::size_t samples = 0;
};

SimRun run_scenario(const std::string& name, const std::string& filter, double duration_s) {
  sim::Simulation simulation(sim::builtin_scenario(name));
  TrackerConfig config;
  config.filter = filter;
  Tracker tracker(config);
  SimRun r;
  double sum_i = 0.0, sum_h = 0.0;
  const auto end_ns = static_cast<std::int64_t>(duration_s * 1e9);
  while (simulation.time_ns() < end_ns) {
    const auto sample = simulation.advance_to_next_imu_sample();
    if (!sample) break;
    const auto estimate = tracker.update(*sample);
    // Samples fall on integrator steps for the built-ins, so the state is the truth at the sample.
    if (!estimate || sample->timestamp_ns != simulation.time_ns() || sample->timestamp_ns < 5'000'000'000)
      continue;
    const OrientationError e = orientation_error(estimate->q_world_body, simulation.state().q_world_body);
    sum_i += e.inclination_rad * e.inclination_rad;
    sum_h += e.heading_rad * e.heading_rad;
    ++r.samples;
  }
  const double to_deg = 180.0 / std::numbers::pi;
  r.rms_inclination_deg = std::sqrt(sum_i / static_cast<double>(r.samples)) * to_deg;
  r.rms_heading_deg = std::sqrt(sum_h / static_cast<double>(r.samples)) * to_deg;
  return r;
}

TEST(FiltersOnSimulation, ComplementaryFollowsTheTumblingBody) {
  const SimRun r = run_scenario("tumbling", "complementary", 30.0);
  ASSERT_GT(r.samples, 1000u);
  EXPECT_LT(r.rms_inclination_deg, 2.0);
  EXPECT_LT(r.rms_heading_deg, 3.0);
}

TEST(FiltersOnSimulation, ComplementaryOnTheTurntable) {
  const SimRun r = run_scenario("turntable", "complementary", 30.0);
  ASSERT_GT(r.samples, 1000u);
  EXPECT_LT(r.rms_inclination_deg, 1.0);
  EXPECT_LT(r.rms_heading_deg, 2.0);
}

}  // namespace
}  // namespace imud::fusion
