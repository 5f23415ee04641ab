// Filters on simulated scenarios with known truth and bias (analytic motion, seeded noise).
#include "analytic_motion.hpp"

#include "imud/fusion/complementary_filter.hpp"
#include "imud/fusion/gyro_filter.hpp"
#include "imud/fusion/metrics.hpp"
#include "imud/fusion/tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <optional>
#include <numbers>

namespace imud::fusion {
namespace {
using testing::angle_deg;
using testing::SensorModel;
using testing::TwoAxisMotion;

constexpr double kRad2Deg = 180.0 / std::numbers::pi;

struct RunStats {
  double rms_total_deg = 0.0;
  double rms_heading_deg = 0.0;
  double rms_inclination_deg = 0.0;
  double final_error_deg = 0.0;
  Estimate last;
};

// Runs a tracker at `rate_hz` for `duration_s` over q(t) / ω(t); errors are taken over t ≥ score_from_s.
RunStats run(Tracker& tracker, SensorModel& sensors, const std::function<Quat(double)>& q_of_t,
             const std::function<Vec3(double)>& omega_of_t, double rate_hz, double duration_s,
             double score_from_s,
             const std::function<Vec3(double)>& kinetic_world = [](double) { return Vec3::Zero(); },
             const std::function<void(double, ImuSample&)>& tamper = nullptr) {
  RunStats st;
  double sum_t = 0, sum_h = 0, sum_i = 0;
  int n = 0;
  const int steps = static_cast<int>(std::lround(duration_s * rate_hz));
  for (int k = 0; k <= steps; ++k) {
    const double t = k / rate_hz;
    ImuSample s = sensors.sample(std::llround(t * 1e9), q_of_t(t), omega_of_t(t), kinetic_world(t));
    if (tamper) tamper(t, s);
    const auto e = tracker.update(s);
    if (!e) continue;
    st.last = *e;
    if (t >= score_from_s) {
      const OrientationError err = orientation_error(e->q_world_body, q_of_t(t));
      sum_t += err.total_rad * err.total_rad;
      sum_h += err.heading_rad * err.heading_rad;
      sum_i += err.inclination_rad * err.inclination_rad;
      ++n;
    }
  }
  st.rms_total_deg = std::sqrt(sum_t / n) * kRad2Deg;
  st.rms_heading_deg = std::sqrt(sum_h / n) * kRad2Deg;
  st.rms_inclination_deg = std::sqrt(sum_i / n) * kRad2Deg;
  st.final_error_deg = angle_deg(st.last.q_world_body, q_of_t(steps / rate_hz));
  return st;
}

// The motion starts after `rest_s` of rest at q(0) (the start-up rest in which the bias is learnt).
struct DelayedMotion {
  TwoAxisMotion motion;
  double rest_s = 3.0;
  double scale = 0.4;  // slows the motion to ~2 rad/s peaks, a hand-held movement
  Quat q(double t) const { return motion.q_world_body(t < rest_s ? 0.0 : scale * (t - rest_s)); }
  Vec3 w(double t) const {
    if (t < rest_s) return Vec3::Zero();
    return scale * motion.omega_body_rad_s(scale * (t - rest_s));
  }
};

SensorModel realistic_sensors(std::uint64_t seed) {
  SensorModel m;
  m.gyro_bias_rad_s = Vec3(0.01, -0.015, 0.008);  // ~0.6-0.9 °/s per axis
  m.gyro_noise_rad_s = 0.004;
  m.accel_noise_m_s2 = 0.05;
  m.mag_noise_uT = 0.5;
  m.rng.seed(seed);
  return m;
}

// The complementary filter's tests name it (the tracker's default filter is the layered one).
TrackerConfig complementary_config() {
  TrackerConfig c;
  c.filter = "complementary";
  return c;
}

TEST(GyroFilter, LearnsBiasAtStartupRestAndIntegrates) {
  const DelayedMotion dm;
  SensorModel sensors = realistic_sensors(1);
  TrackerConfig c;
  c.filter = "gyro";
  c.initial_q_world_body = dm.q(0.0);  // isolates integration from the noisy first reading
  Tracker t(c);
  const RunStats st = run(t, sensors, [&](double s) { return dm.q(s); }, [&](double s) { return dm.w(s); },
                          200.0, 23.0, 3.0);
  // The rest mean of 1.5 s of 200 Hz noise at 0.004 rad/s: σ ≈ 0.0002 rad/s per axis.
  EXPECT_LT((st.last.gyro_bias_rad_s - sensors.gyro_bias_rad_s).norm(), 0.001)
      << st.last.gyro_bias_rad_s.transpose() << " rest samples " << t.counters().rest_samples;
  // Residual bias over 20 s drifts a few hundredths of a degree; noise random-walks a little more.
  EXPECT_LT(st.final_error_deg, 1.0) << st.last.gyro_bias_rad_s.transpose() << " rest samples " << t.counters().rest_samples;
  EXPECT_GT(t.counters().rest_samples, 200u);
}

TEST(GyroFilter, WithoutRestTheBiasDrifts) {
  // The same motion with no rest at the start: the bias is never learnt and q drifts at ~1°/s.
  DelayedMotion dm;
  dm.rest_s = 0.0;
  SensorModel sensors = realistic_sensors(2);
  TrackerConfig c;
  c.filter = "gyro";
  Tracker t(c);
  const RunStats st = run(t, sensors, [&](double s) { return dm.q(s); }, [&](double s) { return dm.w(s); },
                          200.0, 20.0, 0.0);
  EXPECT_GT(st.final_error_deg, 5.0);
  EXPECT_EQ(t.counters().rest_samples, 0u);
}

TEST(GyroFilter, AHeldRowWaitsForTheNextNewReading) {
  // A gyro read every second row (the row repeats its reading between): each new reading is the
  // mean rate over the two rows since the last one, so about one axis the angle after it is the
  // sum of reading × 2 dt. The held row between is predicted with the rate on the line through the
  // last two readings, each at its interval's middle, taken at the middle of the held row
  // (HeldRateLine); with one reading so far, with that reading. Integrating each row's repeat
  // instead puts every reading a row late.
  GyroFilter f(IntegratorKind::exponential);
  f.initialize(Quat::Identity());
  constexpr double kDt = 0.01;
  double angle_rad = 0.0, omega_rad_s = 0.0;
  int last_new_row = 0;
  // The last two readings and the middles of their intervals [s].
  double before_rad_s = 0.0, before_mid_s = 0.0, last_mid_s = 0.0;
  int readings = 0;
  for (int row = 1; row <= 200; ++row) {
    FilterStep step;
    step.dt_s = kDt;
    step.gyro_held = row % 2 == 0;
    if (!step.gyro_held) {
      before_rad_s = omega_rad_s;
      before_mid_s = last_mid_s;
      omega_rad_s = 3.0 * std::sin(0.05 * row);  // a new reading, over the rows since the last
      angle_rad += omega_rad_s * (row - last_new_row) * kDt;
      last_mid_s = 0.5 * (last_new_row + row) * kDt;
      last_new_row = row;
      ++readings;
    }
    step.omega_body_rad_s = Vec3(0.0, 0.0, omega_rad_s);
    f.update(step);
    double held_rate_rad_s = omega_rad_s;
    if (readings >= 2) {
      const double t_s = (row - 0.5) * kDt;  // the middle of the held row
      held_rate_rad_s += (omega_rad_s - before_rad_s) * (t_s - last_mid_s) / (last_mid_s - before_mid_s);
    }
    const double expected_rad = step.gyro_held ? angle_rad + held_rate_rad_s * kDt : angle_rad;
    const double got_rad = 2.0 * std::atan2(f.q_world_body().z(), f.q_world_body().w());
    ASSERT_NEAR(std::remainder(got_rad - expected_rad, 2.0 * std::numbers::pi), 0.0, 1e-9) << "row " << row;
  }
}

TEST(ComplementaryFilter, TracksMotionWithBiasAndNoise9D) {
  const DelayedMotion dm;
  SensorModel sensors = realistic_sensors(3);
  Tracker t(complementary_config());
  const RunStats st = run(t, sensors, [&](double s) { return dm.q(s); }, [&](double s) { return dm.w(s); },
                          200.0, 63.0, 3.0);
  EXPECT_LT(st.rms_inclination_deg, 0.5);
  EXPECT_LT(st.rms_heading_deg, 1.0);
  EXPECT_EQ(t.counters().mag_disturbed, 0u);
}

TEST(ComplementaryFilter, ConvergesFromAWrongInitialOrientation) {
  // Given a 40° wrong start, gravity and the magnetometer pull it to the truth.
  const Quat truth(Eigen::AngleAxisd(0.5, Vec3(1, -2, 0.5).normalized()));
  SensorModel sensors = realistic_sensors(4);
  TrackerConfig c = complementary_config();
  c.initial_q_world_body = Quat(Eigen::AngleAxisd(40.0 / kRad2Deg, Vec3(0.2, 1, 0.3).normalized())) * truth;
  Tracker t(c);
  const RunStats st = run(t, sensors, [&](double) { return truth; }, [](double) { return Vec3::Zero(); },
                          100.0, 200.0, 190.0);  // heading τ ≈ 33 s by default
  EXPECT_LT(st.rms_total_deg, 0.5);
}

TEST(ComplementaryFilter, Without6DMagnetometerHeadingIsFreeButInclinationHolds) {
  const DelayedMotion dm;
  SensorModel sensors = realistic_sensors(5);
  sensors.with_mag = false;
  Tracker t(complementary_config());
  const RunStats st = run(t, sensors, [&](double s) { return dm.q(s); }, [&](double s) { return dm.w(s); },
                          200.0, 63.0, 3.0);
  EXPECT_LT(st.rms_inclination_deg, 0.5);
}

TEST(ComplementaryFilter, MagnetometerNeverTiltsRollAndPitch) {
  // No gravity correction; a magnetometer whose field is rotated 30° about a tilted axis after the
  // start-up (checks off so it is used): heading may move, inclination must not.
  ComplementaryParams p;
  p.accel_gain_per_s = 0.0;
  p.mag_gain_per_s = 2.0;
  p.mag_norm_tolerance_uT.reset();
  p.mag_dip_tolerance_rad.reset();
  ComplementaryFilter f(p);
  const Quat truth(Eigen::AngleAxisd(0.7, Vec3(0.3, 0.5, 0.8).normalized()));
  f.initialize(truth);
  const Vec3 m_world(0, 20, -44);
  const Quat wrong_field(Eigen::AngleAxisd(0.5, Vec3(1, 1, 1).normalized()));
  for (int k = 0; k < 2000; ++k) {
    const Vec3 m_body = truth.conjugate() * (k < 200 ? m_world : Vec3(wrong_field * m_world));
    FilterStep step;
    step.dt_s = 0.01;
    step.mag_uT = &m_body;
    f.update(step);
  }
  const OrientationError e = orientation_error(f.q_world_body(), truth);
  EXPECT_GT(e.heading_rad * kRad2Deg, 5.0);  // the field did pull the heading
  EXPECT_LT(e.inclination_rad * kRad2Deg, 1e-9);
}

TEST(ComplementaryFilter, RejectsLinearAccelerationAndMagneticDisturbance) {
  const DelayedMotion dm;
  SensorModel sensors = realistic_sensors(6);
  TrackerConfig c = complementary_config();
  c.complementary.accel_rejection_m_s2 = 1.0;
  Tracker t(c);
  // 20–25 s: the device moved back and forth sideways, 6 m/s² peak at 1 Hz (a movement that starts
  // and ends at rest, as hand-held ones do: the world-frame low-pass averages it out, which a
  // constant push lasting seconds would defeat); 30–40 s: a 40 µT magnet near the sensor.
  auto kinetic = [](double s) -> Vec3 {
    return s >= 20 && s < 25 ? Vec3(6.0 * std::sin(2.0 * std::numbers::pi * (s - 20.0)), 0, 0) : Vec3(Vec3::Zero());
  };
  auto magnet = [](double s, ImuSample& smp) {
    if (s >= 30 && s < 40) *smp.mag_uT += Vec3(40, -10, 5);
  };
  const RunStats st = run(t, sensors, [&](double s) { return dm.q(s); }, [&](double s) { return dm.w(s); },
                          200.0, 50.0, 3.0, kinetic, magnet);
  // ‖a‖ = √(g² + (6 sin)²) exceeds g + 1 m/s² while |sin| > 0.757: 45% of the burst's 1000 samples.
  EXPECT_GE(t.counters().accel_rejected, 400u);
  EXPECT_LE(t.counters().accel_rejected, 500u);
  EXPECT_GE(t.counters().mag_disturbed, 10u * 200u * 9u / 10u);
  EXPECT_LT(st.rms_inclination_deg, 0.7);
  EXPECT_LT(st.rms_heading_deg, 1.5);
}

// A vigorous back-and-forth translation, up and down and sideways, with the body held still at a
// known tilt: kinetic acceleration a(t) = A sin(2π f t) along (1, 0, 1)/√2 in the world, A = 2.5 g,
// f = 2 Hz, for 10 s (zero mean: the body ends where it started, at rest). Many readings then have a
// norm near 1 g, among them some pointing down (A sin ≈ −2g along the vertical part). The truth is
// the tilt, so the inclination error of the filter is known exactly.
double inclination_rms_under_shaking(std::optional<double> rejection_m_s2) {
  const Quat q_true(Eigen::AngleAxisd(0.4, Vec3(1.0, 0.5, 0.0).normalized()));
  SensorModel sensors;  // ideal sensors: any error is the filter's
  TrackerConfig c = complementary_config();
  c.initial_q_world_body = q_true;
  c.complementary.accel_rejection_m_s2 = rejection_m_s2;
  Tracker tracker(c);
  const Vec3 direction = Vec3(1.0, 0.0, 1.0).normalized();
  auto kinetic = [&](double t) -> Vec3 {
    if (t < 5.0 || t >= 15.0) return Vec3::Zero();
    return 2.5 * kStandardGravity_m_s2 * std::sin(2.0 * std::numbers::pi * 2.0 * (t - 5.0)) * direction;
  };
  const RunStats st = run(tracker, sensors, [&](double) { return q_true; },
                          [](double) { return Vec3(Vec3::Zero()); }, 200.0, 25.0, 5.0, kinetic);
  return st.rms_inclination_deg;
}

TEST(ComplementaryFilter, AccelRejectionKeepsInclinationUnderZeroMeanShaking) {
  const double without = inclination_rms_under_shaking(std::nullopt);
  const double with_rejection = inclination_rms_under_shaking(5.0);
  // The world-frame low-pass averages the shaking out; rejection must not undo that (it did when
  // rejected readings were kept out of the low-pass: the accepted subset is not zero-mean).
  // (Before that fix: 1.35° without, 19.2° with.) The bound leaves room for the ripple a 3 s
  // low-pass lets through at 2.5 g.
  EXPECT_LT(without, 2.0);
  EXPECT_LT(with_rejection, 2.0);
  EXPECT_LE(with_rejection, without + 0.05);
}

TEST(ComplementaryFilter, StateRoundTrip) {
  ComplementaryFilter a;
  a.initialize(Quat(Eigen::AngleAxisd(0.3, Vec3::UnitY())));
  const Vec3 accel(1.0, 0.5, 9.7);
  for (int k = 0; k < 50; ++k) {
    FilterStep step;
    step.dt_s = 0.01;
    step.omega_body_rad_s = Vec3(0.1, 0.2, -0.1);
    step.accel_m_s2 = &accel;
    a.update(step);
  }
  ComplementaryFilter b;
  b.set_state(a.state());
  EXPECT_EQ(b.q_world_body().coeffs(), a.q_world_body().coeffs());
  EXPECT_EQ(b.state().time_since_start_s, a.state().time_since_start_s);
}

}  // namespace
}  // namespace imud::fusion
