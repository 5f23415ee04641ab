// The layered filter's parts against their mathematics: the Butterworth low-pass (DC gain, cutoff,
// roll-off), the bias Kalman filter (convergence to a known bias, its covariance), the magnetic
// disturbance detector (norm and dip tests, rejection budget), and the filter's layers (tilt from
// gravity alone, heading from the field alone: a field with a wrong dip never tilts it).
#include "imud/fusion/bias_kalman.hpp"
#include "imud/fusion/butterworth_lowpass.hpp"
#include "imud/fusion/estimate.hpp"
#include "imud/fusion/imu_sample.hpp"
#include "imud/fusion/layered_filter.hpp"
#include "imud/fusion/metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace imud::fusion {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kPi = std::numbers::pi;

TEST(ButterworthLowpass, PassesConstantsAndFollowsTheMeanAtFirst) {
  const double tau = 1.0, dt = 0.01;
  const ButterworthCoefficients k = butterworth_coefficients(tau, dt);
  // DC gain (b0 + b1 + b2) / (1 + a1 + a2) is 1.
  EXPECT_NEAR((k.b0 + k.b1 + k.b2) / (1.0 + k.a1 + k.a2), 1.0, 1e-12);
  ButterworthLowpass<1> lp;
  Eigen::Matrix<double, 1, 1> x;
  // Mean phase: the output is the running mean of 1, 3 → 2.
  x << 1.0;
  lp.update(x, 0.0, tau, k);
  x << 3.0;
  EXPECT_NEAR(lp.update(x, dt, tau, k)(0), 2.0, 1e-12);
  // A constant input stays constant through the switch to the biquad and after it.
  ButterworthLowpass<1> c;
  x << 5.0;
  for (int i = 0; i < 1000; ++i) EXPECT_NEAR(c.update(x, dt, tau, k)(0), 5.0, 1e-9) << i;
}

TEST(ButterworthLowpass, NewCoefficientsPassAConstantUnchanged) {
  // From τ = 3 s to 1 s and back at 100 Hz (a catch-up after a gyro clip): a constant input stays
  // itself through both switches (moved as they were, the states made it 58 % of itself, then
  // 233 %). A step just before the switch goes on settling as a step does: between the old and
  // the new value, never beyond.
  const double dt = 0.01;
  const ButterworthCoefficients slow = butterworth_coefficients(3.0, dt), fast = butterworth_coefficients(1.0, dt);
  ButterworthLowpass<1> lp;
  Eigen::Matrix<double, 1, 1> x;
  x << 9.8;
  for (int i = 0; i < 1000; ++i) lp.update(x, dt, 3.0, slow);
  for (int i = 0; i < 300; ++i) EXPECT_NEAR(lp.update(x, dt, 3.0, fast)(0), 9.8, 1e-9) << i;
  for (int i = 0; i < 300; ++i) EXPECT_NEAR(lp.update(x, dt, 3.0, slow)(0), 9.8, 1e-9) << i;
  x << 10.8;
  for (int i = 0; i < 20; ++i) lp.update(x, dt, 3.0, slow);
  for (int i = 0; i < 1000; ++i) {
    const double y = lp.update(x, dt, 3.0, fast)(0);
    EXPECT_GE(y, 9.8 - 1e-9) << i;
    EXPECT_LE(y, 10.8 * 1.05) << i;  // a Butterworth step overshoots by 4.3 %
  }
}

TEST(ButterworthLowpass, GainAtCutoffAndRollOff) {
  // |H(f)| = 1 / √(1 + (f/f_c)⁴) for a second-order Butterworth, f_c = √2 / (2π τ).
  const double tau = 1.0, dt = 0.001;
  const double fc = std::numbers::sqrt2 / (2.0 * kPi * tau);
  const ButterworthCoefficients k = butterworth_coefficients(tau, dt);
  for (const double ratio : {1.0, 10.0}) {
    const double f = ratio * fc;
    ButterworthLowpass<1> lp;
    Eigen::Matrix<double, 1, 1> x;
    double peak = 0.0;
    const int n = static_cast<int>(40.0 / dt);
    for (int i = 0; i < n; ++i) {
      x << std::sin(2.0 * kPi * f * i * dt);
      const double y = lp.update(x, dt, 1e-9, k)(0);  // no mean phase
      if (i > n / 2) peak = std::max(peak, std::abs(y));
    }
    EXPECT_NEAR(peak, 1.0 / std::sqrt(1.0 + std::pow(ratio, 4)), 0.01) << ratio;
  }
}

TEST(BiasKalman, RestUpdatesConvergeToTheGyroMean) {
  BiasKalman kf;
  const Vec3 bias(0.01, -0.02, 0.005);
  const double p0 = kf.state().covariance(0, 0);
  for (int i = 0; i < 2000; ++i) {
    kf.predict(0.01);
    kf.update_at_rest(bias);
  }
  EXPECT_LT((kf.bias_rad_s() - bias).norm(), 1e-5);
  EXPECT_LT(kf.state().covariance(0, 0), 0.01 * p0);
}

TEST(BiasKalman, MotionUpdatesSeeOnlyTheHorizontalRows) {
  // H = I (body = world): the x and y rows measure the bias, the z row is the weak prior towards 0.
  BiasKalman kf;
  const Vec3 bias(0.01, -0.02, 0.015);
  for (int i = 0; i < 20000; ++i) {
    kf.predict(0.01);
    kf.update_in_motion(bias, Mat3::Identity(), false);
  }
  EXPECT_NEAR(kf.bias_rad_s().x(), bias.x(), 1e-4);
  EXPECT_NEAR(kf.bias_rad_s().y(), bias.y(), 1e-4);
  EXPECT_NEAR(kf.bias_rad_s().z(), 0.0, 1e-4);
  // With the vertical row measured (the heading layer), z converges as well.
  BiasKalman kf9;
  for (int i = 0; i < 30000; ++i) {
    kf9.predict(0.01);
    kf9.update_in_motion(bias, Mat3::Identity(), true);
  }
  EXPECT_NEAR(kf9.bias_rad_s().z(), bias.z(), 1e-3);
}

TEST(BiasKalman, DisagreementsAndEstimateAreClipped) {
  BiasKalmanParams p;
  BiasKalman kf(p);
  for (int i = 0; i < 5000; ++i) {
    kf.predict(0.01);
    kf.update_at_rest(Vec3::Constant(1.0));  // 57 °/s: not a bias
  }
  EXPECT_LE(kf.bias_rad_s().maxCoeff(), p.clip_rad_s + 1e-15);
}

double sin_dip_of(double dip_rad) { return std::sin(dip_rad); }

TEST(MagDisturbanceDetector, LearnsAFieldThenRejectsNormAndDipChanges) {
  MagDisturbanceParams p;
  MagDisturbanceDetector d(p);
  const double dt = 0.01, dip = 63.0 * kDeg;
  double factor = 0.0;
  // Still sensor, steady field: the first reference is learnt without rotation.
  for (int i = 0; i < static_cast<int>((p.new_field_first_s + 1.0) / dt); ++i)
    factor = d.update(45.0, sin_dip_of(dip), 0.0, dt);
  EXPECT_FALSE(d.disturbed());
  EXPECT_EQ(factor, 1.0);
  // Norm 15 % up: disturbed, the field is not used.
  for (int i = 0; i < 100; ++i) factor = d.update(45.0 * 1.15, sin_dip_of(dip), 0.0, dt);
  EXPECT_TRUE(d.disturbed());
  EXPECT_EQ(factor, 0.0);
  // Back to normal: trusted again after min_undisturbed_s.
  for (int i = 0; i < 100; ++i) factor = d.update(45.0, sin_dip_of(dip), 0.0, dt);
  EXPECT_FALSE(d.disturbed());
  // Dip 15° off (tolerance 10°), norm right: disturbed; 5° off: not.
  for (int i = 0; i < 100; ++i) d.update(45.0, sin_dip_of(dip - 15.0 * kDeg), 0.0, dt);
  EXPECT_TRUE(d.disturbed());
  for (int i = 0; i < 100; ++i) d.update(45.0, sin_dip_of(dip), 0.0, dt);
  for (int i = 0; i < 100; ++i) d.update(45.0, sin_dip_of(dip - 5.0 * kDeg), 0.0, dt);
  EXPECT_FALSE(d.disturbed());
}

TEST(MagDisturbanceDetector, ALongDisturbanceIsUsedAtReducedGainAfterTheBudget) {
  MagDisturbanceParams p;
  MagDisturbanceDetector d(p);
  const double dt = 0.01;
  // 40 s undisturbed: the reference is learnt and the rejection budget (spent at start, refilled at
  // rejection_factor times real time) is full again.
  for (int i = 0; i < 4000; ++i) d.update(45.0, 0.9, 0.0, dt);
  double factor = 1.0;
  // A still sensor next to a magnet: never learnt as a new field (no rotation), rejected for
  // max_rejection_s, then used at 1/rejection_factor.
  for (int i = 0; i < static_cast<int>((p.max_rejection_s - 1.0) / dt); ++i) factor = d.update(70.0, 0.9, 0.0, dt);
  EXPECT_EQ(factor, 0.0);
  for (int i = 0; i < static_cast<int>(2.0 / dt); ++i) factor = d.update(70.0, 0.9, 0.0, dt);
  EXPECT_EQ(factor, 1.0 / p.rejection_factor);
}

// Specific force and field of a still sensor with orientation q_world_body.
Vec3 gravity_in_body(const Quat& q) { return q.conjugate() * Vec3(0.0, 0.0, kStandardGravity_m_s2); }
Vec3 field_in_body(const Quat& q, const Vec3& field_world) { return q.conjugate() * field_world; }

TEST(LayeredFilter, TiltConvergesToGravityWithinAFewTimeConstants) {
  const Quat q_true = from_axis_angle(Vec3(1.0, 0.5, 0.0).normalized(), 30.0 * kDeg);
  LayeredFilter f;
  f.initialize(Quat::Identity());
  const Vec3 a = gravity_in_body(q_true);
  FilterStep step;
  step.accel_m_s2 = &a;
  step.dt_s = 0.0;
  f.update(step);
  step.dt_s = 0.005;
  for (int i = 0; i < static_cast<int>(5.0 * f.params().accel_tau_s / step.dt_s); ++i) f.update(step);
  EXPECT_LT(orientation_error(f.q_world_body(), q_true).inclination_rad, 0.01 * kDeg);
  EXPECT_EQ(f.status() & kStatusInitializing, 0u);
}

TEST(LayeredFilter, TheFieldTurnsHeadingOnlyEvenWithAWrongDip) {
  // True orientation: tilted 20° and turned 50° from north. The filter starts level at the right
  // tilt but 50° off in heading, and sees a field whose dip is far from the earth's (a field
  // that would tilt a filter correcting in 3D). The heading converges; the tilt never moves.
  const Quat q_true = from_axis_angle(Vec3::UnitZ(), 50.0 * kDeg) * from_axis_angle(Vec3::UnitX(), 20.0 * kDeg);
  const Quat q_start = from_axis_angle(Vec3::UnitX(), 20.0 * kDeg);
  LayeredParams p;
  p.mag_rejection = false;
  LayeredFilter f(p);
  f.initialize(q_start);
  const Vec3 a = gravity_in_body(q_true);
  const Vec3 m = field_in_body(q_true, Vec3(0.0, 30.0, -10.0));
  FilterStep step;
  step.accel_m_s2 = &a;
  step.mag_uT = &m;
  double worst_inclination = 0.0;
  for (int i = 0; i < static_cast<int>(6.0 * p.mag_tau_s / 0.005); ++i) {
    step.dt_s = i == 0 ? 0.0 : 0.005;
    f.update(step);
    worst_inclination = std::max(worst_inclination, orientation_error(f.q_world_body(), q_true).inclination_rad);
  }
  EXPECT_LT(worst_inclination, 1e-6);
  EXPECT_LT(orientation_error(f.q_world_body(), q_true).heading_rad, 0.05 * kDeg);
}

TEST(LayeredFilter, GyroAloneIsExactStrapdown) {
  // No accelerometer, no field: a constant rate about a fixed axis turns by ω t exactly.
  LayeredFilter f;
  f.initialize(Quat::Identity());
  const Vec3 omega(0.3, -0.2, 0.5);
  FilterStep step;
  step.omega_body_rad_s = omega;
  step.dt_s = 0.0;
  f.update(step);
  step.dt_s = 0.01;
  for (int i = 0; i < 1000; ++i) f.update(step);
  const Quat expected = exp_rotation_vector(omega * 10.0);
  EXPECT_LT(angle_between(f.q_world_body(), expected), 1e-9);
  EXPECT_NE(f.status() & kStatusAccelRejected, 0u);
  EXPECT_EQ(f.status() & kStatusInitializing, 0u);  // no accelerometer: no tilt start-up to wait for
}

/// The largest inclination error over the last `score_s` of a steady turn about world x at
/// `rate_rad_s`, every reading the exact mean over its interval (the gyro's is the rate itself; the
/// accelerometer's, gravity g (0, sin φ, cos φ) in the body at turn angle φ, averages to
/// g (0, (cos φ0 − cos φ1), (sin φ1 − sin φ0)) / (φ1 − φ0)).
double steady_turn_inclination_error_rad(const LayeredParams& p, double rate_rad_s, double dt_s, double duration_s,
                                         double score_s) {
  LayeredFilter f(p);
  f.initialize(Quat::Identity());
  FilterStep step;
  step.omega_body_rad_s = Vec3(rate_rad_s, 0.0, 0.0);
  step.dt_s = 0.0;
  f.update(step);
  step.dt_s = dt_s;
  double worst = 0.0;
  const int n = static_cast<int>(std::lround(duration_s / dt_s));
  for (int k = 1; k <= n; ++k) {
    const double phi0 = rate_rad_s * (k - 1) * dt_s, phi1 = rate_rad_s * k * dt_s;
    const Vec3 a = (kStandardGravity_m_s2 / (phi1 - phi0)) *
                   Vec3(0.0, std::cos(phi0) - std::cos(phi1), std::sin(phi1) - std::sin(phi0));
    step.accel_m_s2 = &a;
    f.update(step);
    if (k * dt_s > duration_s - score_s) {
      const Quat q_true = from_axis_angle(Vec3::UnitX(), phi1);
      worst = std::max(worst, orientation_error(f.q_world_body(), q_true).inclination_rad);
    }
  }
  return worst;
}

TEST(LayeredFilter, ReadingsThatAreIntervalMeansAreTakenAtTheIntervalsMiddle) {
  // 3 rad/s at 100 Hz: a reading at the end of its interval would be ω Δt / 2 = 0.015 rad off, and
  // under a steady turn the accelerometer low-pass keeps that offset as a tilt error.
  LayeredParams at_end;
  at_end.midpoint_readings = false;
  const double middle_rad = steady_turn_inclination_error_rad(LayeredParams{}, 3.0, 0.01, 30.0, 10.0);
  const double end_rad = steady_turn_inclination_error_rad(at_end, 3.0, 0.01, 30.0, 10.0);
  EXPECT_LT(middle_rad, 0.01 * kDeg);
  EXPECT_NEAR(end_rad, 0.015, 0.003);
}

TEST(LayeredFilter, LatencyCompensationPredictsWithTheCurrentRate) {
  LayeredParams p;
  p.output_lead_s = 0.004;
  LayeredFilter lead(p);
  LayeredFilter plain;
  lead.initialize(Quat::Identity());
  plain.initialize(Quat::Identity());
  FilterStep step;
  step.omega_body_rad_s = Vec3(0.0, 0.0, 2.0);
  step.dt_s = 0.01;
  for (int i = 0; i < 10; ++i) {
    lead.update(step);
    plain.update(step);
  }
  const Quat expected = plain.q_world_body() * exp_rotation_vector(Vec3(0.0, 0.0, 2.0 * 0.004));
  EXPECT_LT(angle_between(lead.q_world_body(), expected), 1e-12);
}

}  // namespace
}  // namespace imud::fusion
