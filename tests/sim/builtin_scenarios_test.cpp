// The built-in scenarios: they parse, run forever, and move the way their names say.

#include "imud/sim/builtin_scenarios.hpp"
#include "imud/sim/simulation.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace {

namespace fusion = imud::fusion;
using imud::sim::Vec3;

TEST(BuiltinScenarios, NamesAndUnbounded) {
  EXPECT_THAT(imud::sim::builtin_scenario_names(), testing::ElementsAre("at-rest", "turntable", "tumbling", "wobble"));
  for (const auto& name : imud::sim::builtin_scenario_names()) {
    const auto sc = imud::sim::builtin_scenario(name);
    EXPECT_FALSE(sc.duration_ns) << name;
    EXPECT_EQ(sc.name, name);
  }
  EXPECT_THAT([] { imud::sim::builtin_scenario("spinning"); },
              testing::ThrowsMessage<imud::sim::ScenarioError>(testing::HasSubstr("at-rest, turntable, tumbling, wobble")));
}

TEST(BuiltinScenarios, EachProducesFiniteSamplesAt200Hz) {
  for (const auto& name : imud::sim::builtin_scenario_names()) {
    imud::sim::Simulation sim(imud::sim::builtin_scenario(name));
    for (int k = 0; k < 200; ++k) {
      const auto s = sim.advance_to_next_imu_sample();
      ASSERT_TRUE(s) << name;
      EXPECT_EQ(s->timestamp_ns, k * 5'000'000LL) << name;
      EXPECT_TRUE(s->gyro_rad_s.allFinite() && s->accel_m_s2->allFinite() && s->mag_uT->allFinite()) << name;
    }
    EXPECT_FALSE(sim.finished());
  }
}

TEST(BuiltinScenarios, TurntableTurns45DegreesPerSecondAboutUp) {
  imud::sim::Simulation sim(imud::sim::builtin_scenario("turntable"));
  while (sim.time_ns() < 2'000'000'000) sim.step();
  EXPECT_NEAR((sim.omega_world_rad_s() - Vec3(0.0, 0.0, std::numbers::pi / 4.0)).norm(), 0.0, 1e-12);
  // After 2 s: 90° about z on top of the 20° tilt about x.
  const auto q0 = fusion::from_axis_angle(Vec3::UnitX(), 20.0 * std::numbers::pi / 180.0);
  const auto expected = fusion::from_axis_angle(Vec3::UnitZ(), std::numbers::pi / 2.0) * q0;
  EXPECT_LT(fusion::angle_between(sim.state().q_world_body, expected), 1e-9);
}

TEST(BuiltinScenarios, TumblingFlipsItsIntermediateAxis) {
  imud::sim::Simulation sim(imud::sim::builtin_scenario("tumbling"));
  double min_dot = 1.0;
  while (sim.time_ns() < 8'000'000'000) {
    sim.step();
    min_dot = std::min(min_dot, (fusion::to_matrix(sim.state().q_world_body) * Vec3::UnitY()).y());
  }
  EXPECT_LT(min_dot, -0.9);
}

TEST(BuiltinScenarios, WobbleMovesButStaysBounded) {
  imud::sim::Simulation sim(imud::sim::builtin_scenario("wobble"));
  const auto q0 = sim.state().q_world_body;
  double max_angle = 0.0;
  while (sim.time_ns() < 10'000'000'000) {
    sim.step();
    max_angle = std::max(max_angle, fusion::angle_between(q0, sim.state().q_world_body));
  }
  EXPECT_GT(max_angle, 5.0 * std::numbers::pi / 180.0);
  EXPECT_LT(max_angle, 60.0 * std::numbers::pi / 180.0);
}

TEST(BuiltinScenarios, AtRestHoldsStill) {
  imud::sim::Simulation sim(imud::sim::builtin_scenario("at-rest"));
  while (sim.time_ns() < 1'000'000'000) sim.step();
  EXPECT_EQ(sim.state().q_world_body.coeffs(), fusion::Quat::Identity().coeffs());
  EXPECT_EQ(sim.state().x_world_m, Vec3::Zero());
}

}  // namespace
