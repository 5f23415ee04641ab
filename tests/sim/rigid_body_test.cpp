// Rigid-body dynamics against closed-form physics.

#include "imud/sim/integrators.hpp"
#include "imud/sim/rigid_body.hpp"
#include "imud/sim/scenario.hpp"
#include "imud/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace {

using imud::sim::IntegratorMethod;
using imud::sim::Mat3;
using imud::sim::Quat;
using imud::sim::RigidBody;
using imud::sim::RigidBodyState;
using imud::sim::Vec3;
using imud::sim::Wrench;
namespace fusion = imud::fusion;

const imud::sim::WrenchFunction kNoWrench = [](std::int64_t, const RigidBodyState&) { return Wrench{}; };

RigidBodyState run(IntegratorMethod m, const RigidBody& body, RigidBodyState s, std::int64_t h_ns, int steps,
                   const imud::sim::WrenchFunction& w = kNoWrench) {
  for (int n = 0; n < steps; ++n) s = imud::sim::integrate_step(m, body, s, n * h_ns, h_ns, w);
  return s;
}

TEST(RigidBody, WorldRateIsRIinvRtL) {
  // Body turned 30° about z, I = diag(1, 2, 3), L_world = (1, 0, 0). By hand:
  // L_body = Rᵀ L = (c, −s, 0); ω_body = (c, −s/2, 0); ω_world = R ω_body = (c² + s²/2, sc/2, 0)
  // = (0.875, √3/8, 0). The lecture's Rᵀ I⁻¹ R L would give (0.875, −√3/8, 0).
  const RigidBody body(1.0, Vec3(1.0, 2.0, 3.0).asDiagonal());
  RigidBodyState s;
  s.q_world_body = fusion::from_axis_angle(Vec3::UnitZ(), std::numbers::pi / 6.0);
  s.L_world_kg_m2_s = Vec3(1.0, 0.0, 0.0);
  const Vec3 w = body.omega_world_rad_s(s);
  EXPECT_NEAR(w.x(), 0.875, 1e-15);
  EXPECT_NEAR(w.y(), std::sqrt(3.0) / 8.0, 1e-15);
  EXPECT_NEAR(w.z(), 0.0, 1e-15);
  const Vec3 wb = body.omega_body_rad_s(s);
  EXPECT_NEAR(wb.x(), std::sqrt(3.0) / 2.0, 1e-15);
  EXPECT_NEAR(wb.y(), -0.25, 1e-15);
  // T = ½ ω_bodyᵀ I ω_body = ½ (3/4 · 1 + 1/16 · 2) = 0.4375.
  EXPECT_NEAR(body.kinetic_energy_J(s), 0.4375, 1e-15);
}

TEST(RigidBody, RejectsBadMassAndInertia) {
  EXPECT_THROW(RigidBody(0.0, Mat3::Identity()), std::invalid_argument);
  EXPECT_THROW(RigidBody(1.0, Vec3(1.0, -1.0, 1.0).asDiagonal()), std::invalid_argument);
  Mat3 asym = Mat3::Identity();
  asym(0, 1) = 0.1;
  EXPECT_THROW(RigidBody(1.0, asym), std::invalid_argument);
}

TEST(RigidBody, FreeFallClosedFormPerIntegrator) {
  // ẍ = g from x0, v0. Exact: x(t) = x0 + v0 t + ½ g t². The Euler variants have known first-order
  // errors, summed by hand: explicit x_n = x0 + h Σ_{k<n} v_k = x0 + v0 t + ½ g t² − ½ g h t;
  // semi-implicit x_n = x0 + h Σ_{k=1..n} v_k = x0 + v0 t + ½ g t² + ½ g h t. RK4 is exact for a
  // quadratic.
  const RigidBody body(2.0, Mat3::Identity());
  const Vec3 g(0.0, 0.0, -9.81), x0(1.0, 2.0, 3.0), v0(0.5, 0.0, 2.0);
  const imud::sim::WrenchFunction gravity = [&](std::int64_t, const RigidBodyState&) {
    return Wrench{2.0 * g, Vec3::Zero()};
  };
  RigidBodyState s0;
  s0.x_world_m = x0;
  s0.P_world_kg_m_s = 2.0 * v0;
  const double h = 0.01, t = 1.0;
  const Vec3 exact = x0 + v0 * t + 0.5 * g * t * t;
  const auto x_rk4 = run(IntegratorMethod::rk4, body, s0, 10'000'000, 100, gravity).x_world_m;
  const auto x_ee = run(IntegratorMethod::explicit_euler, body, s0, 10'000'000, 100, gravity).x_world_m;
  const auto x_si = run(IntegratorMethod::semi_implicit_euler, body, s0, 10'000'000, 100, gravity).x_world_m;
  EXPECT_LT((x_rk4 - exact).norm(), 1e-12);
  EXPECT_LT((x_ee - (exact - 0.5 * g * h * t)).norm(), 1e-12);
  EXPECT_LT((x_si - (exact + 0.5 * g * h * t)).norm(), 1e-12);
}

TEST(RigidBody, ConstantSpinAboutPrincipalAxis) {
  // Spin ω = 2 rad/s about the body's z axis (a principal axis of diag(1, 2, 3)), body initially
  // turned by q0. The axis stays fixed in the world, q(t) = exp(ω t ẑ_world) q0 with ẑ_world = R0 ẑ.
  const RigidBody body(1.0, Vec3(1.0, 2.0, 3.0).asDiagonal());
  const Quat q0 = fusion::from_axis_angle(Vec3(1.0, 1.0, 0.0).normalized(), 0.7);
  const Vec3 axis_world = fusion::to_matrix(q0) * Vec3::UnitZ();
  const double omega = 2.0;
  RigidBodyState s0;
  s0.q_world_body = q0;
  s0.L_world_kg_m2_s = body.angular_momentum_world(q0, omega * axis_world);
  const std::int64_t h_ns = 1'000'000;
  const int steps = 2000;  // t = 2 s
  const double t = 2.0, h = 1e-3;
  const Quat exact = fusion::exp_rotation_vector(omega * t * axis_world) * q0;

  EXPECT_LT(fusion::angle_between(run(IntegratorMethod::rk4, body, s0, h_ns, steps).q_world_body, exact), 1e-10);
  // Exponential map with constant world rate: exact.
  EXPECT_LT(fusion::angle_between(run(IntegratorMethod::semi_implicit_euler, body, s0, h_ns, steps).q_world_body, exact),
            1e-10);
  // Explicit Euler + normalize turns q by 2 atan(h ω / 2) per step instead of h ω (q + h ½ω q has
  // the angle's tangent): after n steps the angle is n · 2 atan(h ω / 2).
  const double ee_angle = steps * 2.0 * std::atan(h * omega / 2.0);
  const Quat ee_expected = fusion::exp_rotation_vector(ee_angle * axis_world) * q0;
  EXPECT_LT(fusion::angle_between(run(IntegratorMethod::explicit_euler, body, s0, h_ns, steps).q_world_body, ee_expected),
            1e-10);
}

TEST(RigidBody, TorqueFreeAsymmetricBodyConservesMomentumAndEnergyWithRk4) {
  // Bound stated: with RK4 at h = 1 ms, |ω| ≈ 1.3 rad/s, the relative drift of kinetic energy over
  // 10 s (10⁴ steps) is below 1e-9 (the local error is O((h|ω|)^5) ≈ 1e-15 per step); |L| is
  // conserved to rounding (τ = 0 leaves L untouched by every integrator) and so is |L_body| = |Rᵀ L|.
  const RigidBody body(1.0, Vec3(1.0, 2.0, 3.0).asDiagonal());
  RigidBodyState s;
  s.q_world_body = fusion::from_axis_angle(Vec3(0.2, -1.0, 0.4).normalized(), 1.1);
  s.L_world_kg_m2_s = body.angular_momentum_world(s.q_world_body, Vec3(1.0, 0.5, -0.7));
  const double L0 = s.L_world_kg_m2_s.norm();
  const double T0 = body.kinetic_energy_J(s);
  double max_energy_drift = 0.0;
  for (int n = 0; n < 10'000; ++n) {
    s = imud::sim::integrate_step(IntegratorMethod::rk4, body, s, n * 1'000'000LL, 1'000'000, kNoWrench);
    max_energy_drift = std::max(max_energy_drift, std::abs(body.kinetic_energy_J(s) - T0) / T0);
  }
  EXPECT_LT(max_energy_drift, 1e-9);
  EXPECT_NEAR(s.L_world_kg_m2_s.norm(), L0, 1e-14 * L0);
  const Vec3 L_body = fusion::to_matrix(s.q_world_body).transpose() * s.L_world_kg_m2_s;
  EXPECT_NEAR(L_body.norm(), L0, 1e-12 * L0);
  // The body did tumble: ω_body changed direction (it is not a steady spin).
  EXPECT_GT((body.omega_body_rad_s(s) - Vec3(1.0, 0.5, -0.7)).norm(), 0.1);
}

// Min over 20 s of (R(t) a) · (R(0) a) for body axis a, spinning at 2 rad/s about a with a 0.5 %
// perturbation on the other two axes.
double min_axis_alignment(int axis) {
  const RigidBody body(1.0, Vec3(1.0, 2.0, 3.0).asDiagonal());
  Vec3 omega_body = Vec3::Constant(0.01);
  omega_body(axis) = 2.0;
  RigidBodyState s;
  s.L_world_kg_m2_s = body.angular_momentum_world(s.q_world_body, omega_body);
  const Vec3 a0 = Vec3::Unit(axis);
  double min_dot = 1.0;
  for (int n = 0; n < 10'000; ++n) {  // 2 ms steps: h|ω| = 4e-3 keeps RK4 far inside its accuracy
    s = imud::sim::integrate_step(IntegratorMethod::rk4, body, s, n * 2'000'000LL, 2'000'000, kNoWrench);
    min_dot = std::min(min_dot, (fusion::to_matrix(s.q_world_body) * a0).dot(a0));
  }
  return min_dot;
}

TEST(RigidBody, DzhanibekovIntermediateAxisFlipsOthersStayStable) {
  // Intermediate axis (I₂ = 2): the perturbation grows as exp(ω √((I₂−I₁)(I₃−I₂)/(I₁I₃)) t) =
  // exp(1.15 t), so within 20 s the body's y axis turns over in the world: its dot with the initial
  // direction goes near −1.
  EXPECT_LT(min_axis_alignment(1), -0.9);
  // Minor (x, I = 1) and major (z, I = 3) axes: the perturbation only precesses; the axis stays
  // within about 0.5 % · ω-ratio of where it was.
  EXPECT_GT(min_axis_alignment(0), 0.99);
  EXPECT_GT(min_axis_alignment(2), 0.99);
}

TEST(RigidBody, ForcePointIsFixedInTheBodyFromItsStart) {
  // F = (0, 0, 1) N at the world point (1, 0, 0) from t = 0, body at identity then. Evaluated with
  // the body turned 90° about z, the material point is now at (0, 1, 0): τ = (0, 1, 0) × (0, 0, 1)
  // = (1, 0, 0). (A world-fixed point would give (1, 0, 0) × (0, 0, 1) = (0, −1, 0).)
  imud::sim::Scenario sc;
  sc.gravity_world_m_s2.setZero();
  sc.forces.push_back({Vec3(0.0, 0.0, 1.0), Vec3(1.0, 0.0, 0.0), 0, std::nullopt});
  const imud::sim::Simulation sim(sc);
  RigidBodyState turned;
  turned.q_world_body = fusion::from_axis_angle(Vec3::UnitZ(), std::numbers::pi / 2.0);
  const Wrench w = sim.wrench(0, turned);
  EXPECT_NEAR((w.torque_world_N_m - Vec3(1.0, 0.0, 0.0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((w.force_world_N - Vec3(0.0, 0.0, 1.0)).norm(), 0.0, 1e-15);
}

TEST(RigidBody, PivotHoldsPositionAndOnlyRotationEvolves) {
  imud::sim::Scenario sc;
  sc.pivot = true;
  sc.position_world_m = Vec3(1.0, 2.0, 3.0);
  sc.inertia_body_kg_m2 = Mat3::Identity();
  // 1 N m about z for 1 s: L = 1, ω = 1 rad/s, angle = ½ t² = 0.5 rad at t = 1 s (I = 1).
  sc.torques.push_back({Vec3(0.0, 0.0, 1.0), false, 0.0, 0.0, 0, std::nullopt});
  sc.duration_ns = 1'000'000'000;
  imud::sim::Simulation sim(sc);
  while (!sim.finished()) sim.step();
  EXPECT_EQ(sim.state().x_world_m, Vec3(1.0, 2.0, 3.0));
  EXPECT_EQ(sim.state().P_world_kg_m_s, Vec3::Zero());
  EXPECT_NEAR(fusion::angle_between(sim.state().q_world_body, fusion::from_axis_angle(Vec3::UnitZ(), 0.5)), 0.0, 1e-10);
}

}  // namespace
