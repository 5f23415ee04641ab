// The lecture's quiz: a sphere (r = 1 m, m = 1 kg, I_body = 2/5 · 1), at rest at x0 = 0 with R0 = 1,
// gravity g, and a push F = (4 cos 30°, 4 sin 30°, 0) = (2√3, 2, 0) N at p = (−1, 0, 0) applied for
// the first step only. Explicit Euler with step h; where is it at t2?
//
// Derivation by hand (explicit Euler: Y_{n+1} = Y_n + h Ẏ(Y_n), q normalized after each step):
//   t0: v0 = P0/m = 0, ω0 = I⁻¹ L0 = 0, Ṗ0 = F + m g, L̇0 = (p − x0) × F
//       (p − x0) × F = (−1, 0, 0) × (2√3, 2, 0) = (0·0 − 0·2, 0·2√3 − (−1)·0, (−1)·2 − 0·2√3) = (0, 0, −2)
//   t1: x1 = x0 + h v0 = 0          q1 = q0 + h ½ [0, ω0] ⊗ q0 = q0 = [1, 0, 0, 0]
//       P1 = h (F + m g)             L1 = h (0, 0, −2)
//   t2 (F is off now): v1 = P1/m = h (F/m + g),  ω1 = R1 I⁻¹ R1ᵀ L1 = L1 / (2/5) = (0, 0, −5h)
//       x2 = x1 + h v1 = h² (F/m + g) = h² (2√3, 2 + g_y, 0) for g = (0, g_y, 0)
//       q1 + h ½ [0, ω1] ⊗ q1 = [1, 0, 0, 0] + h ½ [0, 0, 0, −5h] = [1, 0, 0, −5h²/2]
//       q2 = [1, 0, 0, −5h²/2] / √(1 + 25h⁴/4)
//       P2 = P1 + h m g = h (F + 2 m g),  L2 = L1 (no torque)
// With h = 0.01 and g = (0, −9.81, 0):
//       x2 = (3.4641016e-4, −7.81e-4, 0) m
//       q2 = [1, 0, 0, −2.5e-4] / √(1 + 6.25e-8) = [0.99999996875, 0, 0, −2.49999992e-4]
// (a rotation of 2·atan(2.5e-4) = 5.0e-4 rad about −z).

#include "imud/sim/integrators.hpp"
#include "imud/sim/scenario.hpp"
#include "imud/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

namespace {

using imud::sim::Quat;
using imud::sim::Vec3;

const Vec3 kF(4.0 * std::cos(std::numbers::pi / 6.0), 4.0 * std::sin(std::numbers::pi / 6.0), 0.0);
const Vec3 kG(0.0, -9.81, 0.0);

struct QuizAnswer {
  Vec3 x2;
  Quat q2;
  Vec3 P2;
  Vec3 L2;
};

// The closed form derived above, in h (m = 1, I = 2/5).
QuizAnswer hand_answer(double h) {
  QuizAnswer a;
  a.x2 = h * h * (kF + kG);
  const double z = -2.5 * h * h;
  const double n = std::sqrt(1.0 + z * z);
  a.q2 = Quat(1.0 / n, 0.0, 0.0, z / n);
  a.P2 = h * (kF + 2.0 * kG);
  a.L2 = Vec3(0.0, 0.0, -2.0 * h);
  return a;
}

std::string quiz_toml(double h) {
  const std::string hs = std::to_string(h);
  return "[body]\nmass = 1.0\ninertia = [0.4, 0.4, 0.4]\nposition = [0.0, 0.0, 0.0]\n"
         "orientation = [1.0, 0.0, 0.0, 0.0]\nvelocity = [0.0, 0.0, 0.0]\nangular_velocity = [0.0, 0.0, 0.0]\n"
         "[world]\ngravity = [0.0, -9.81, 0.0]\n"
         "[[force]]\nvector = [3.4641016151377544, 2.0, 0.0]\npoint = [-1.0, 0.0, 0.0]\nstart = 0.0\nduration = " +
         hs + "\n[integrator]\nmethod = \"explicit-euler\"\nstep = " + hs + "\n[run]\nduration = " +
         std::to_string(2.0 * h) + "\n";
}

void expect_answer(const imud::sim::RigidBodyState& s, double h) {
  const QuizAnswer a = hand_answer(h);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.x_world_m(i), a.x2(i), 1e-15) << "x axis " << i;
    EXPECT_NEAR(s.P_world_kg_m_s(i), a.P2(i), 1e-14) << "P axis " << i;
    EXPECT_NEAR(s.L_world_kg_m2_s(i), a.L2(i), 1e-15) << "L axis " << i;
  }
  EXPECT_NEAR(s.q_world_body.w(), a.q2.w(), 1e-15);
  EXPECT_NEAR(s.q_world_body.x(), 0.0, 1e-15);
  EXPECT_NEAR(s.q_world_body.y(), 0.0, 1e-15);
  EXPECT_NEAR(s.q_world_body.z(), a.q2.z(), 1e-15);
}

TEST(Quiz, HandAnswerNumbersForH001) {
  // The numbers of the derivation, written out, so the closed form itself is checked once.
  const QuizAnswer a = hand_answer(0.01);
  EXPECT_NEAR(a.x2.x(), 3.4641016151377544e-4, 1e-18);
  EXPECT_NEAR(a.x2.y(), -7.81e-4, 1e-18);
  EXPECT_NEAR(a.q2.w(), 0.99999996875, 1e-12);
  EXPECT_NEAR(a.q2.z(), -2.49999992187e-4, 1e-14);
}

TEST(Quiz, ExplicitEulerStepsGiveHandAnswer) {
  for (double h : {0.01, 0.005, 0.1}) {
    const imud::sim::RigidBody body(1.0, 0.4 * imud::sim::Mat3::Identity());
    const auto h_ns = static_cast<std::int64_t>(std::llround(h * 1e9));
    const Vec3 p(-1.0, 0.0, 0.0);
    const imud::sim::WrenchFunction wrench = [&](std::int64_t t_ns, const imud::sim::RigidBodyState& s) {
      imud::sim::Wrench w;
      w.force_world_N = 1.0 * kG;
      if (t_ns < h_ns) {  // only during the first step
        w.force_world_N += kF;
        w.torque_world_N_m = (p - s.x_world_m).cross(kF);
      }
      return w;
    };
    imud::sim::RigidBodyState s;
    s = imud::sim::integrate_step(imud::sim::IntegratorMethod::explicit_euler, body, s, 0, h_ns, wrench);
    s = imud::sim::integrate_step(imud::sim::IntegratorMethod::explicit_euler, body, s, h_ns, h_ns, wrench);
    SCOPED_TRACE("h = " + std::to_string(h));
    expect_answer(s, h);
  }
}

TEST(Quiz, ScenarioFileThroughSimulationGivesHandAnswer) {
  for (double h : {0.01, 0.005}) {
    SCOPED_TRACE("h = " + std::to_string(h));
    imud::sim::Simulation sim(imud::sim::parse_scenario(quiz_toml(h), "quiz.toml"));
    int steps = 0;
    while (!sim.finished()) {
      sim.step();
      ++steps;
    }
    EXPECT_EQ(steps, 2);
    EXPECT_EQ(sim.time_ns(), std::llround(2.0 * h * 1e9));
    expect_answer(sim.state(), h);
  }
}

}  // namespace
