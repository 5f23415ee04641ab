// Clipped, held and duplicated readings (issue 18): the saturation detector on its own, and the
// tracker's handling of readings that repeat bit for bit.
#include "analytic_motion.hpp"

#include "imud/fusion/estimate.hpp"
#include "imud/fusion/saturation_detector.hpp"
#include "imud/fusion/tracker.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace imud::fusion {
namespace {

using testing::angle_deg;

constexpr std::int64_t kStep = 10'000'000;  // 100 Hz
constexpr double kRadToDeg = 57.29577951308232;

TEST(SaturationDetector, LearnsARailFromReadingsPinnedAtTheLargestValue) {
  // Quantized to 1e-3 rad/s; rising to 7.4 and pinned there.
  SaturationDetector d(std::nullopt, kGyroRailFloor_rad_s);
  const double rising[] = {6.0, 6.5, 7.0, 7.3};
  for (double w : rising) EXPECT_EQ(d.update(Vec3(0.001, w, -0.002)), 0u);
  // Pinned: the first kPinnedReadings − 1 readings at the rail are not known to be one yet.
  for (int k = 1; k < kPinnedReadings; ++k) EXPECT_EQ(d.update(Vec3(0.001, 7.4, -0.002)), 0u) << k;
  EXPECT_EQ(d.update(Vec3(0.001, 7.4, -0.002)), 0b010u);
  ASSERT_TRUE(d.learnt_rail(1, true).has_value());
  EXPECT_EQ(*d.learnt_rail(1, true), 7.4);
  EXPECT_FALSE(d.learnt_rail(1, false).has_value());
  // Off the rail and back: clipped at once, also within a count (1e-3) of it.
  EXPECT_EQ(d.update(Vec3(0.0, 6.0, 0.0)), 0u);
  EXPECT_EQ(d.update(Vec3(0.0, 7.399, 0.0)), 0b010u);
  EXPECT_EQ(d.update(Vec3(0.0, 7.397, 0.0)), 0u);
}

TEST(SaturationDetector, SmallRepeatedValuesAndExceededPeaksAreNoRail) {
  SaturationDetector d(std::nullopt, kGyroRailFloor_rad_s);
  // A device at rest repeats the same small values: below any full scale.
  for (int k = 0; k < 100; ++k) EXPECT_EQ(d.update(Vec3(0.001, 0.0, -0.001)), 0u);
  // A slow peak repeats a level (3.0) at the largest value so far: taken for a rail…
  for (int k = 0; k < kPinnedReadings; ++k) d.update(Vec3(3.0, 0.0, 0.0));
  EXPECT_TRUE(d.learnt_rail(0, true).has_value());
  // …until a reading goes beyond it: a rail is never exceeded.
  EXPECT_EQ(d.update(Vec3(3.5, 0.0, 0.0)), 0u);
  EXPECT_FALSE(d.learnt_rail(0, true).has_value());
  EXPECT_EQ(d.update(Vec3(3.0, 0.0, 0.0)), 0u);
}

TEST(SaturationDetector, AStatedRangeClipsAtOnceWithinItsSlack) {
  SaturationDetector d(34.9, kGyroRailFloor_rad_s);
  EXPECT_EQ(d.update(Vec3(0.0, 0.0, 34.9 * (1.0 - 0.5 * kStatedRangeSlack))), 0b100u);
  EXPECT_EQ(d.update(Vec3(-35.0, 0.0, 1.0)), 0b001u);
  EXPECT_EQ(d.update(Vec3(30.0, 0.0, 1.0)), 0u);
}

TEST(TrackerHeld, ClippedGyroCountsAndFlagsWithoutAStatedRange) {
  // The stream of the held-out logger: rates pinned at 7.4 rad/s, and imuctl fuse counted 0.
  TrackerConfig c;
  c.filter = "gyro";
  c.initial_q_world_body = Quat::Identity();
  Tracker t(c);
  std::uint64_t flagged = 0;
  for (int k = 0; k < 20; ++k) {
    ImuSample s;
    s.timestamp_ns = k * kStep;
    s.gyro_rad_s = Vec3(0.01 * (k % 3), k < 10 ? 0.7 * k : 7.4, 0.0);  // 6.3 at k = 9, then 7.4
    const auto e = t.update(s);
    ASSERT_TRUE(e.has_value());
    if (e->status & kStatusSaturated) ++flagged;
  }
  // Rows 10..19 are on the rail; it is known from the kPinnedReadings-th of them on.
  EXPECT_EQ(flagged, static_cast<std::uint64_t>(10 - (kPinnedReadings - 1)));
  EXPECT_EQ(t.counters().gyro_saturated, flagged);
}

TEST(TrackerHeld, HeldGyroIsIntegratedOverTheRealTimeBetweenReadings) {
  // A 50 Hz gyro in 100 Hz rows: row 1 repeats row 0, row 2 is the mean rate over the 20 ms since
  // row 0. The layered filter (no accelerometer, no field: nothing but the gyro) turns by
  // 1 rad/s · 20 ms; integrating row by row would give 0 · 10 ms + 1 rad/s · 10 ms.
  TrackerConfig c;
  c.initial_q_world_body = Quat::Identity();
  c.layered.rest_bias = false;
  Tracker t(c);
  const Vec3 readings[] = {Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(0, 0, 1.0)};
  std::optional<Estimate> e;
  for (int k = 0; k < 3; ++k) {
    ImuSample s;
    s.timestamp_ns = k * kStep;
    s.gyro_rad_s = readings[k];
    e = t.update(s);
    ASSERT_TRUE(e.has_value());
    EXPECT_EQ(static_cast<bool>(e->status & kStatusHeld), k == 1) << k;
  }
  EXPECT_NEAR(angle_deg(e->q_world_body, Quat::Identity()), 0.02 * kRadToDeg, 1e-9);
  EXPECT_EQ(t.counters().gyro_held, 1u);
}

TEST(TrackerHeld, AHeldRowIsPredictedAlongTheRatesLine) {
  // A 50 Hz gyro in 100 Hz rows under a constant angular acceleration about z: ω(t) = ω0 + α t, each
  // new reading the exact mean over the 20 ms since the last one, ω0 + α (t − 10 ms). The yaw is
  // then ω0 t + α t²/2 on every row: on new rows by the integration of interval means, on held rows
  // only if the rate is taken on the line through the last two readings (HeldRateLine). The last
  // reading alone would lag by α · 15 ms over the 10 ms: 3e-4 rad here.
  TrackerConfig c;
  c.initial_q_world_body = Quat::Identity();
  c.layered.rest_bias = false;
  Tracker t(c);
  constexpr double kOmega0 = 0.5, kAlpha = 2.0;  // rad/s, rad/s²
  Vec3 reading = Vec3::Zero();
  double worst_held_rad = 0.0;
  int held_rows = 0;
  for (int k = 0; k <= 200; ++k) {
    const double t_s = k * 0.01;
    if (k % 2 == 0) reading = Vec3(0.0, 0.0, kOmega0 + kAlpha * (t_s - 0.01));
    ImuSample s;
    s.timestamp_ns = k * kStep;
    s.gyro_rad_s = reading;
    const auto e = t.update(s);
    ASSERT_TRUE(e.has_value());
    if (k < 4) continue;  // the line needs two readings after the first
    const double yaw_rad = 2.0 * std::atan2(e->q_world_body.z(), e->q_world_body.w());
    const double truth_rad = kOmega0 * t_s + 0.5 * kAlpha * t_s * t_s;
    EXPECT_NEAR(yaw_rad, truth_rad, 1e-9) << "row " << k;
    if (e->status & kStatusHeld) {
      ++held_rows;
      worst_held_rad = std::max(worst_held_rad, std::abs(yaw_rad - truth_rad));
    }
  }
  EXPECT_GT(held_rows, 90);
  EXPECT_LT(worst_held_rad, 1e-9);
}

TEST(TrackerHeld, HeldAccelAndFieldAreNoNewReadingNotARejection) {
  TrackerConfig c;
  c.initial_q_world_body = Quat::Identity();
  Tracker t(c);
  ImuSample s;
  s.accel_m_s2 = Vec3(0.01, 0.02, kStandardGravity_m_s2);
  s.mag_uT = Vec3(0.1, 20.0, -44.0);
  for (int k = 0; k < 4; ++k) {
    s.timestamp_ns = k * kStep;
    s.gyro_rad_s = Vec3(0.001 * k, 0.0, 0.0);
    const auto e = t.update(s);
    ASSERT_TRUE(e.has_value());
    EXPECT_EQ(static_cast<bool>(e->status & kStatusHeld), k > 0) << k;
    EXPECT_FALSE(e->status & kStatusAccelRejected) << k;
    if (k > 0) {  // the first has no field reference yet
      EXPECT_FALSE(e->status & kStatusMagDisturbed) << k;
    }
    EXPECT_EQ(e->accel_m_s2.has_value(), k == 0) << k;  // a held reading is not passed on as new
  }
  EXPECT_EQ(t.counters().accel_held, 3u);
  EXPECT_EQ(t.counters().mag_held, 3u);
  EXPECT_EQ(t.counters().gyro_held, 0u);
  // Repeated for kMaxHold_s, a reading is a new reading of the same value (a sensor reading a
  // constant must still count).
  s.timestamp_ns = static_cast<std::int64_t>(kMaxHold_s * 1e9);
  const auto again = t.update(s);
  ASSERT_TRUE(again.has_value());
  EXPECT_TRUE(again->accel_m_s2.has_value());
  EXPECT_EQ(t.counters().accel_held, 3u);
  // A duplicated row (same time) is dropped and counted: never a zero interval.
  EXPECT_FALSE(t.update(s).has_value());
  EXPECT_EQ(t.counters().dropped_duplicate_time, 1u);
}

}  // namespace
}  // namespace imud::fusion
