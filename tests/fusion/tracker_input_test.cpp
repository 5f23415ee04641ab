// Every bad-input rule of the tracker (input_guard.hpp): dropped or handled, counted, flagged, and
// never a NaN orientation.
#include "analytic_motion.hpp"

#include "imud/fusion/tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace imud::fusion {
namespace {
using testing::angle_deg;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::int64_t kStep = 10'000'000;  // 100 Hz

ImuSample still(std::int64_t t_ns, const Vec3& gyro = Vec3::Zero()) {
  ImuSample s;
  s.timestamp_ns = t_ns;
  s.gyro_rad_s = gyro;
  s.accel_m_s2 = Vec3(0, 0, kStandardGravity_m_s2);
  s.mag_uT = Vec3(0, 20, -44);
  return s;
}

TrackerConfig gyro_config() {
  TrackerConfig c;
  c.filter = "gyro";
  c.initial_q_world_body = Quat::Identity();
  return c;
}

bool unit_and_finite(const Estimate& e) {
  return e.q_world_body.coeffs().allFinite() && std::abs(e.q_world_body.norm() - 1.0) < 1e-12;
}

TEST(TrackerConfig, DefaultsAndNames) {
  const TrackerConfig c;
  EXPECT_EQ(c.filter, "layered");
  EXPECT_EQ(known_filter_names().front(), "layered");
  for (const auto& name : known_filter_names()) {
    TrackerConfig k;
    k.filter = name;
    EXPECT_NO_THROW(Tracker{k}) << name;
  }
  TrackerConfig bad;
  bad.filter = "kalman";
  EXPECT_THROW(Tracker{bad}, std::invalid_argument);
  TrackerConfig gap;
  gap.gap_threshold_s = 0.0;
  EXPECT_THROW(Tracker{gap}, std::invalid_argument);
}

TEST(TrackerInput, NonFiniteGyroIsDroppedAndCounted) {
  Tracker t(gyro_config());
  ASSERT_TRUE(t.update(still(0)).has_value());
  for (double bad : {kNaN, kInf, -kInf}) {
    ImuSample s = still(kStep, Vec3(0, bad, 0));
    EXPECT_FALSE(t.update(s).has_value());
  }
  EXPECT_EQ(t.counters().dropped_nonfinite_gyro, 3u);
  const auto e = t.update(still(kStep));  // the same time is fine: nothing was accepted at it
  ASSERT_TRUE(e.has_value());
  EXPECT_TRUE(unit_and_finite(*e));
}

TEST(TrackerInput, NonFiniteAccelAndMagAreTreatedAsAbsent) {
  Tracker t(TrackerConfig{});
  t.update(still(0));
  ImuSample s = still(kStep);
  s.accel_m_s2 = Vec3(kNaN, 0, 9.8);
  s.mag_uT = Vec3(0, kInf, 0);
  const auto e = t.update(s);
  ASSERT_TRUE(e.has_value());
  EXPECT_TRUE(unit_and_finite(*e));
  EXPECT_TRUE(e->status & kStatusAccelRejected);
  EXPECT_TRUE(e->status & kStatusMagDisturbed);
  EXPECT_FALSE(e->accel_m_s2.has_value());  // never published as NaN
  EXPECT_FALSE(e->mag_uT.has_value());
  EXPECT_EQ(t.counters().accel_nonfinite, 1u);
  EXPECT_EQ(t.counters().mag_nonfinite, 1u);
}

TEST(TrackerInput, ImplausibleReadingsAreDroppedOrAbsentNotIntegrated) {
  Tracker t(TrackerConfig{});
  ASSERT_TRUE(t.update(still(0)).has_value());
  // A rate of 1e30 rad/s (a corrupt frame with a good checksum) is not motion: dropped.
  EXPECT_FALSE(t.update(still(kStep, Vec3(0, 1e30, 0))).has_value());
  EXPECT_FALSE(t.update(still(kStep, Vec3(-2e3, 0, 0))).has_value());
  EXPECT_EQ(t.counters().dropped_implausible_gyro, 2u);
  // 4,000 °/s (70 rad/s) is a real sensor's full scale: integrated.
  ASSERT_TRUE(t.update(still(kStep, Vec3(0, 0, 70.0))).has_value());
  ImuSample s = still(2 * kStep);
  s.accel_m_s2 = Vec3(0, 0, 1e12);
  s.mag_uT = Vec3(-1e9, 0, 0);
  const auto e = t.update(s);
  ASSERT_TRUE(e.has_value());
  EXPECT_TRUE(unit_and_finite(*e));
  EXPECT_FALSE(e->accel_m_s2.has_value());
  EXPECT_FALSE(e->mag_uT.has_value());
  EXPECT_EQ(t.counters().accel_implausible, 1u);
  EXPECT_EQ(t.counters().mag_implausible, 1u);
  EXPECT_EQ(t.counters().dropped(), 2u);
}

TEST(TrackerInput, DuplicateAndBackwardTimestampsAreDropped) {
  TrackerConfig c = gyro_config();
  Tracker t(c);
  const Vec3 w(0, 0, 1.0);  // 1 rad/s about z
  t.update(still(0, w));
  t.update(still(kStep, w));
  EXPECT_FALSE(t.update(still(kStep, w)).has_value());
  EXPECT_FALSE(t.update(still(kStep / 2, w)).has_value());
  EXPECT_FALSE(t.update(still(-5 * kStep, w)).has_value());
  EXPECT_EQ(t.counters().dropped_duplicate_time, 1u);
  EXPECT_EQ(t.counters().dropped_backward_time, 2u);
  // Integration resumes from the last accepted time: after t = 2 steps, 0.02 rad about z.
  const auto e = t.update(still(2 * kStep, w));
  ASSERT_TRUE(e.has_value());
  EXPECT_NEAR(angle_deg(e->q_world_body, Quat(Eigen::AngleAxisd(0.02, Vec3::UnitZ()))), 0.0, 1e-9);
  EXPECT_EQ(t.counters().samples_in, 6u);
  EXPECT_EQ(t.counters().samples_accepted, 3u);
}

TEST(TrackerInput, GapIsNotIntegratedAndFlagged) {
  TrackerConfig c = gyro_config();
  c.gap_threshold_s = 0.1;
  Tracker t(c);
  const Vec3 w(0.5, 0, 0);
  t.update(still(0, w));
  const auto before = t.update(still(kStep, w));
  ASSERT_TRUE(before.has_value());
  EXPECT_FALSE(before->status & kStatusGap);
  // 2 s later: the interval is not integrated, the orientation is held.
  const auto after = t.update(still(kStep + 2'000'000'000, w));
  ASSERT_TRUE(after.has_value());
  EXPECT_TRUE(after->status & kStatusGap);
  EXPECT_LT(angle_deg(after->q_world_body, before->q_world_body), 1e-12);
  EXPECT_EQ(t.counters().gaps, 1u);
  // A step exactly at the threshold is integrated.
  const auto next = t.update(still(kStep + 2'000'000'000 + 100'000'000, w));
  ASSERT_TRUE(next.has_value());
  EXPECT_FALSE(next->status & kStatusGap);
  EXPECT_NEAR(angle_deg(next->q_world_body, after->q_world_body), 0.05 * 180 / 3.14159265358979, 1e-9);
}

TEST(TrackerInput, SaturationIsFlaggedAndSaturatedAccelIsNotUsed) {
  TrackerConfig c;
  c.gyro_range_rad_s = 10.0;
  c.accel_range_m_s2 = 16.0;
  c.initial_q_world_body = Quat::Identity();
  Tracker t(c);
  t.update(still(0));
  // A new accelerometer reading (one bit for bit like the last would be held, no new reading); 1e-12
  // m/s² changes the tilt below 1e-13 rad.
  ImuSample saturated_gyro = still(kStep, Vec3(10.0, 0, 0));
  saturated_gyro.accel_m_s2->x() += 1e-12;
  const auto g = t.update(saturated_gyro);
  ASSERT_TRUE(g.has_value());
  EXPECT_TRUE(g->status & kStatusSaturated);
  // The saturated gyro is integrated as measured: 10 rad/s over the 10 ms interval is 0.1 rad. The
  // tilt layer, still averaging at start-up, takes back the mean of the two accelerometer readings'
  // tilts in the inertial frame: 0 and 0.05 rad (the second reading, gravity along body z, is seen
  // at the interval's middle, turned by half the step), so 0.025 rad, which leaves 0.075 rad; to
  // the third-order term of that half-step turn, which is taken to second order: (0.05 rad)³/3.
  EXPECT_NEAR(angle_deg(g->q_world_body, Quat::Identity()), 0.075 * 180 / 3.14159265358979,
              0.05 * 0.05 * 0.05 / 3 * 180 / 3.14159265358979);
  ImuSample s = still(2 * kStep);
  s.accel_m_s2 = Vec3(0, 0, 16.0);
  const auto a = t.update(s);
  ASSERT_TRUE(a.has_value());
  EXPECT_TRUE(a->status & kStatusSaturated);
  EXPECT_TRUE(a->status & kStatusAccelRejected);
  EXPECT_EQ(t.counters().gyro_saturated, 1u);
  EXPECT_EQ(t.counters().accel_saturated, 1u);
}

TEST(TrackerInput, AxisRemapAppliesToAllSensors) {
  TrackerConfig c = gyro_config();
  c.axis_remap = *AxisRemap::parse("y,z,x");
  Tracker t(c);
  ImuSample s = still(0, Vec3(1, 2, 3));
  s.accel_m_s2 = Vec3(4, 5, 6);
  s.mag_uT = Vec3(7, 8, 9);
  const auto e = t.update(s);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(*e->accel_m_s2, Vec3(5, 6, 4));
  EXPECT_EQ(*e->mag_uT, Vec3(8, 9, 7));
  EXPECT_EQ(e->omega_body_rad_s, Vec3(2, 3, 1));
}

TEST(TrackerInput, InitialOrientationFromAccelAndMag) {
  // A device tilted and turned: the first reading alone determines q_world_body.
  const Quat truth(Eigen::AngleAxisd(0.8, Vec3(0.3, -0.4, 0.9).normalized()));
  testing::SensorModel sensors;
  Tracker t(TrackerConfig{});
  const auto e = t.update(sensors.sample(0, truth, Vec3::Zero()));
  ASSERT_TRUE(e.has_value());
  EXPECT_LT(angle_deg(e->q_world_body, truth), 1e-9);
  EXPECT_TRUE(e->status & kStatusInitializing);
}

TEST(TrackerInput, RandomGarbageNeverProducesNaN) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 9);
  const double specials[] = {kNaN, kInf, -kInf, 1e300, -1e300, 0.0, 1e-300};
  for (const auto& name : known_filter_names()) {
    TrackerConfig c;
    c.filter = name;
    c.gyro_range_rad_s = 30.0;
    Tracker t(c);
    std::int64_t time_ns = 0;
    for (int k = 0; k < 20000; ++k) {
      auto value = [&](double scale) { return pick(rng) == 0 ? specials[pick(rng) % 7] : scale * u(rng); };
      ImuSample s;
      const int r = pick(rng);
      time_ns += r == 0 ? -kStep * pick(rng) : r == 1 ? 0 : r == 2 && pick(rng) == 0 ? 50 * kStep : kStep;
      s.timestamp_ns = time_ns;
      s.gyro_rad_s = Vec3(value(20), value(20), value(20));
      if (pick(rng) > 1) s.accel_m_s2 = Vec3(value(15), value(15), value(15));
      if (pick(rng) > 3) s.mag_uT = Vec3(value(60), value(60), value(60));
      const auto e = t.update(s);
      if (e) {
        ASSERT_TRUE(unit_and_finite(*e)) << name << " sample " << k;
        ASSERT_TRUE(e->omega_body_rad_s.allFinite());
        ASSERT_TRUE(e->gyro_bias_rad_s.allFinite());
      }
    }
    const TrackerCounters& n = t.counters();
    EXPECT_EQ(n.samples_in, n.samples_accepted + n.dropped());
    EXPECT_GT(n.dropped_nonfinite_gyro, 0u);
    EXPECT_GT(n.dropped_backward_time, 0u);
    EXPECT_GT(n.dropped_duplicate_time, 0u);
    EXPECT_GT(n.gaps, 0u);
  }
}

}  // namespace
}  // namespace imud::fusion
