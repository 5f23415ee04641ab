// Integrators against closed-form motion: a constant rate about a fixed axis, and a motion about
// changing axes whose body rate is derived analytically (analytic_motion.hpp).
#include "analytic_motion.hpp"

#include "imud/fusion/integrators.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

namespace imud::fusion {
namespace {
using testing::angle_deg;
using testing::TwoAxisMotion;

constexpr double kPi = std::numbers::pi;

TEST(IntegratorNames, ParseAndName) {
  for (auto name : integrator_names()) {
    const auto kind = parse_integrator(name);
    ASSERT_TRUE(kind.has_value()) << name;
    EXPECT_EQ(integrator_name(*kind), name);
  }
  EXPECT_FALSE(parse_integrator("rk4").has_value());
  EXPECT_EQ(Integrator().kind(), IntegratorKind::coning);
}

TEST(ExpRotationVectorFast, MatchesAxisAngleAcrossTheSeriesBoundary) {
  const Vec3 axis = Vec3(0.3, -0.5, 0.8).normalized();
  for (double angle : {0.0, 1e-9, 1e-4, 0.05, 0.0999, 0.1, 0.1001, 0.5, 2.0, kPi}) {
    const Quat q = exp_rotation_vector_fast(angle * axis);
    const Quat expected(std::cos(angle / 2), std::sin(angle / 2) * axis.x(), std::sin(angle / 2) * axis.y(),
                        std::sin(angle / 2) * axis.z());
    EXPECT_NEAR((q.coeffs() - expected.coeffs()).norm(), 0.0, 2e-16) << angle;
  }
}

// The series branch (‖v‖ < 0.1 rad, every step at up to 40 rad/s at 400 Hz) against the closed form
// cos(θ/2), sin(θ/2) n, densely over the branch: equal to within double rounding.
TEST(ExpRotationVectorFast, SeriesIsExactToDoubleAcrossItsRange) {
  const Vec3 axis = Vec3(-0.2, 0.9, 0.4).normalized();
  for (int k = 0; k <= 1000; ++k) {
    const double angle = 0.0999999 * k / 1000.0;
    const Quat q = exp_rotation_vector_fast(angle * axis);
    const double c = std::cos(angle / 2), s = std::sin(angle / 2);
    EXPECT_NEAR(q.w(), c, 2.3e-16) << angle;
    EXPECT_NEAR(q.x(), s * axis.x(), 1e-17 + 2.3e-16 * s) << angle;
    EXPECT_NEAR(q.y(), s * axis.y(), 1e-17 + 2.3e-16 * s) << angle;
    EXPECT_NEAR(q.z(), s * axis.z(), 1e-17 + 2.3e-16 * s) << angle;
  }
}

// Constant rate about a fixed axis: the exact answer after t is a rotation by |ω| t about ω.
TEST(Integrators, ConstantRateFixedAxisExactForExponentialAndConing) {
  const Vec3 omega(0.7, -1.9, 3.1);  // |ω| ≈ 3.7 rad/s
  const double dt = 1.0 / 400.0;
  const int steps = 8000;  // 20 s
  for (IntegratorKind kind : {IntegratorKind::exponential, IntegratorKind::coning}) {
    Integrator integrator(kind);
    Quat q = Quat::Identity();
    for (int k = 0; k < steps; ++k) q = integrator.step(q, omega, dt);
    const double t = steps * dt;
    const Quat expected(Eigen::AngleAxisd(omega.norm() * t, omega.normalized()));
    EXPECT_LT(angle_deg(q, expected), 1e-8) << integrator_name(kind);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
  }
}

// Euler plus normalization turns q by 2 atan(|ω| dt / 2) per step instead of |ω| dt (q ⊗ [1, ω dt/2]
// normalized is exactly that rotation about ω), so its error on this motion is known in closed form.
TEST(Integrators, EulerOnConstantRateFollowsItsClosedForm) {
  const Vec3 omega(0.7, -1.9, 3.1);
  const double dt = 1.0 / 400.0;
  const int steps = 8000;
  Quat q = Quat::Identity();
  for (int k = 0; k < steps; ++k) q = integrate_euler(q, omega, dt);
  const double angle = steps * 2.0 * std::atan(omega.norm() * dt / 2.0);
  const Quat expected(Eigen::AngleAxisd(angle, omega.normalized()));
  EXPECT_LT(angle_deg(q, expected), 1e-8);
  EXPECT_NEAR(q.norm(), 1.0, 1e-15);
}

struct RunResult {
  double worst_error_deg = 0.0;
  double max_rate_rad_s = 0.0;
};

// Samples the motion at t_k = k / rate_hz (noise free) and integrates from the exact q(0).
RunResult run_two_axis(IntegratorKind kind, double rate_hz, double duration_s) {
  const TwoAxisMotion motion;
  Integrator integrator(kind);
  Quat q = motion.q_world_body(0.0);
  integrator.set_previous_rate(motion.omega_body_rad_s(0.0));
  RunResult r;
  const int steps = static_cast<int>(std::lround(duration_s * rate_hz));
  const double dt = 1.0 / rate_hz;
  for (int k = 1; k <= steps; ++k) {
    const double t = k * dt;
    const Vec3 w = motion.omega_body_rad_s(t);
    r.max_rate_rad_s = std::max(r.max_rate_rad_s, w.norm());
    q = integrator.step(q, w, dt);
    r.worst_error_deg = std::max(r.worst_error_deg, angle_deg(q, motion.q_world_body(t)));
  }
  return r;
}

TEST(TwoAxisMotion, BodyRateMatchesNumericalDerivative) {
  // Independent check of the closed-form rate: 2 vec(q* ⊗ q̇) with q̇ from central differences.
  const TwoAxisMotion m;
  for (double t : {0.0, 0.37, 1.9, 7.3, 15.2}) {
    const double h = 1e-6;
    const Quat qd((m.q_world_body(t + h).coeffs() - m.q_world_body(t - h).coeffs()) / (2 * h));
    const Vec3 w = 2.0 * (m.q_world_body(t).conjugate() * qd).vec();
    EXPECT_LT((w - m.omega_body_rad_s(t)).norm(), 1e-8) << t;
  }
}

TEST(Integrators, TwoAxisMotionAt400HzFor20s) {
  const RunResult euler = run_two_axis(IntegratorKind::euler, 400.0, 20.0);
  const RunResult expo = run_two_axis(IntegratorKind::exponential, 400.0, 20.0);
  const RunResult coning = run_two_axis(IntegratorKind::coning, 400.0, 20.0);
  std::printf("two-axis motion, 400 Hz, 20 s, max rate %.2f rad/s: worst error euler %.6f deg, "
              "exponential %.6f deg, coning (default) %.6f deg, euler/coning %.0f\n",
              coning.max_rate_rad_s, euler.worst_error_deg, expo.worst_error_deg,
              coning.worst_error_deg, euler.worst_error_deg / coning.worst_error_deg);
  ::testing::Test::RecordProperty("euler_worst_deg", std::to_string(euler.worst_error_deg));
  ::testing::Test::RecordProperty("coning_worst_deg", std::to_string(coning.worst_error_deg));
  EXPECT_GT(coning.max_rate_rad_s, 4.5);
  EXPECT_LE(coning.worst_error_deg, 0.01);
  EXPECT_GE(euler.worst_error_deg, 50.0 * coning.worst_error_deg);
  EXPECT_LT(coning.worst_error_deg, expo.worst_error_deg);
}

// Halving the step: the one-rate methods are first order (error halves), coning at least second
// order (error drops by about four or more).
TEST(Integrators, ConvergenceOrder) {
  const double e1 = run_two_axis(IntegratorKind::exponential, 200.0, 10.0).worst_error_deg;
  const double e2 = run_two_axis(IntegratorKind::exponential, 400.0, 10.0).worst_error_deg;
  EXPECT_NEAR(e1 / e2, 2.0, 0.4);
  const double c1 = run_two_axis(IntegratorKind::coning, 200.0, 10.0).worst_error_deg;
  const double c2 = run_two_axis(IntegratorKind::coning, 400.0, 10.0).worst_error_deg;
  EXPECT_GT(c1 / c2, 3.5);
}

TEST(Integrators, StaysUnitAndFiniteOnAbsurdRates) {
  for (IntegratorKind kind : {IntegratorKind::euler, IntegratorKind::exponential, IntegratorKind::coning}) {
    Integrator integrator(kind);
    Quat q = Quat::Identity();
    for (double w : {1e3, 1e8, 1e200, 1e308}) {
      q = integrator.step(q, Vec3(w, -w, w), 0.01);
      ASSERT_TRUE(q.coeffs().allFinite()) << integrator_name(kind) << " " << w;
      EXPECT_NEAR(q.norm(), 1.0, 1e-12);
    }
  }
}

TEST(Integrators, ZeroStepAndZeroRateKeepOrientation) {
  const Quat q0(Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()));
  Integrator integrator;
  EXPECT_LT(angle_deg(integrator.step(q0, Vec3::Zero(), 0.01), q0), 1e-12);
  EXPECT_LT(angle_deg(integrator.step(q0, Vec3(1, 2, 3), 0.0), q0), 1e-12);
}

}  // namespace
}  // namespace imud::fusion

namespace imud::fusion {
namespace {

TEST(HeldRateLine, IsTheLineThroughTheReadingsMiddles) {
  // Readings of a rate ω(t) = 1 + 2 t (rad/s, about z) over intervals of 20 and 30 ms: each mean
  // is the rate at its interval's middle. The line's rate for the next 10 ms is ω at their middle.
  const auto rate = [](double t_s) { return Vec3(0.0, 0.0, 1.0 + 2.0 * t_s); };
  HeldRateLine line;
  line.new_reading(rate(0.01), nullptr, 0.02, false);  // [0, 20 ms]
  EXPECT_FALSE(line.has_slope);
  const Vec3 first = rate(0.01);
  line.new_reading(rate(0.035), &first, 0.03, false);  // [20, 50 ms]
  ASSERT_TRUE(line.has_slope);
  EXPECT_NEAR((line.rotation_rad(rate(0.035), 0.01) - 0.01 * rate(0.055)).norm(), 0.0, 1e-12);
  // It reaches one interval (30 ms) ahead: over a hold of 100 ms, the line for 30 ms (the rate at
  // its middle, 65 ms), then the last reading's rate.
  EXPECT_NEAR((line.rotation_rad(rate(0.035), 0.1) - (0.03 * rate(0.065) + 0.07 * rate(0.035))).norm(), 0.0, 1e-12);
  line.new_reading(rate(0.2), &first, 0.03, true);  // a long step starts no line
  EXPECT_FALSE(line.has_slope);
}

TEST(BridgeLostRows, AParabolaAboutOneAxisIsIntegratedExactly) {
  // About a fixed axis the rotation over the step is the integral of the rate. The rate
  // ω(τ) = 0.5 + 3 τ − 20 τ² (rad/s, τ from the middle of the last reading before the step, whose
  // interval was 10 ms): the step runs from τ = 5 ms for 150 ms, and the reading after it stands
  // for the middle of its own 10 ms, τ = 150 ms.
  const Vec3 axis = Vec3(1.0, -2.0, 0.5).normalized();
  const auto rate = [](double tau) { return 0.5 + 3.0 * tau - 20.0 * tau * tau; };
  const auto integral = [](double tau) { return 0.5 * tau + 1.5 * tau * tau - 20.0 / 3.0 * tau * tau * tau; };
  HeldRateLine before;
  before.has_slope = true;
  before.last_reading_dt_s = 0.01;
  before.slope_rad_s2 = 3.0 * axis;  // ω'(0)
  const Quat q0 = exp_rotation_vector(Vec3(0.2, 0.1, -0.3));
  const Quat q = bridge_lost_rows(q0, rate(0.0) * axis, before, rate(0.15) * axis, 0.15, 0.01);
  const double expected_rad = integral(0.155) - integral(0.005);
  EXPECT_LT(angle_deg(q, q0 * exp_rotation_vector(expected_rad * axis)), 1e-10);
  // Without a slope: the mean of the two readings over the step.
  const Quat mean = bridge_lost_rows(q0, rate(0.0) * axis, HeldRateLine{}, rate(0.15) * axis, 0.15, 0.01);
  EXPECT_LT(angle_deg(mean, q0 * exp_rotation_vector(0.075 * (rate(0.0) + rate(0.15)) * axis)), 1e-10);
  EXPECT_GT(angle_deg(mean, q0 * exp_rotation_vector(expected_rad * axis)), 1e-3);
}

TEST(BridgeLostRows, TheNextReadingsSlopeMakesACubicExact) {
  // A cubic rate about a fixed axis, ω(τ) = 0.5 + 3 τ − 20 τ² + 40 τ³ (τ from the middle of the
  // reading before the step; that reading's interval 10 ms, the step 150 ms, the reading after's
  // interval 10 ms, its middle at τ = 150 ms). The parabola cannot follow it; once the next reading
  // gives the slope at the step's end, the Hermite cubic through both ends' rates and slopes is the
  // rate itself, and the rotation is its integral exactly.
  const Vec3 axis = Vec3(0.3, 1.0, -0.4).normalized();
  const auto rate = [](double tau) { return 0.5 + 3.0 * tau - 20.0 * tau * tau + 40.0 * tau * tau * tau; };
  const auto slope = [](double tau) { return 3.0 - 40.0 * tau + 120.0 * tau * tau; };
  const auto integral = [](double tau) {
    return 0.5 * tau + 1.5 * tau * tau - 20.0 / 3.0 * tau * tau * tau + 10.0 * tau * tau * tau * tau;
  };
  HeldRateLine before;
  before.has_slope = true;
  before.last_reading_dt_s = 0.01;
  before.slope_rad_s2 = slope(0.0) * axis;
  const Quat q0 = exp_rotation_vector(Vec3(-0.1, 0.4, 0.2));
  LostRowsBridge bridge;
  const Quat laid = bridge_lost_rows(q0, rate(0.0) * axis, before, rate(0.15) * axis, 0.15, 0.01, &bridge);
  ASSERT_TRUE(bridge.open);
  const double exact_rad = integral(0.155) - integral(0.005);
  EXPECT_GT(angle_deg(laid, q0 * exp_rotation_vector(exact_rad * axis)), 1e-4);  // the parabola is off
  // The next reading, 10 ms on: its rate makes the slope between the two readings' middles the
  // rate's slope at τ = 150 ms; its own step turns by 0.02 rad about the same axis.
  const Vec3 next_rad_s = (rate(0.15) + slope(0.15) * 0.01) * axis;
  const Vec3 step_rad = 0.02 * axis;
  const Quat after_step = laid * exp_rotation_vector(step_rad);
  const Quat closed = close_lost_rows_bridge(bridge, after_step, step_rad, next_rad_s, 0.01);
  EXPECT_FALSE(bridge.open);
  EXPECT_LT(angle_deg(closed, q0 * exp_rotation_vector((exact_rad + 0.02) * axis)), 1e-9);
}

}  // namespace
}  // namespace imud::fusion
