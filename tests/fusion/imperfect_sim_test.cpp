// The filters on simulated trials with the imperfections of real low-cost IMUs and loggers (issue
// 18), each alone against the same trial clean, scored against the simulator's truth at every row:
// a gyro clipped at its full scale, slower sensors held between their readings (gyro every 2nd row,
// accelerometer every 4th), jittered row times and duplicated rows. Each imperfection is an [imu]
// key of the scenario (sim/include/imud/sim/imu_model.hpp). The sensor averages over its interval
// (interval_mean_points), as the filter's defaults assume, and a world-fixed kinetic acceleration
// (a swing, the kind a pendulum or a wand carried by hand has) is added to the specific force, so
// the tilt layer has something to reject.
#include "imud/fusion/clip_bridge.hpp"
#include "imud/fusion/metrics.hpp"
#include "imud/fusion/tracker.hpp"
#include "imud/sim/builtin_scenarios.hpp"
#include "imud/sim/scenario.hpp"
#include "imud/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <optional>
#include <random>
#include <vector>
#include <numbers>
#include <string>

namespace imud::fusion {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// The built-in wobble (a body on a spring-damper pivot driven by three incommensurate torques) with
// its torques tripled: swings of about ±60°, rates up to about 6 rad/s. 100 Hz rows of an averaging
// sensor.
constexpr const char* kImu = R"(
[imu]
rate = 100.0
seed = 3
interval_mean_points = 10
)";
constexpr double kTorqueScale = 3.0;
constexpr std::int64_t kDuration_ns = 130'000'000'000;

struct Trial {
  const char* name;
  const char* imu_keys;  // appended to [imu] and its sensor tables
  bool rows_lost = false;  // the rows of 0.10–0.19 s are dropped every 5 s (lost_row())
};

/// Rows a logger lost: from 10 s on, every 5 s, the next 10 to 19 rows (a fixed pseudo-random
/// length per burst), as the held-out logger's gaps of up to 0.19 s.
bool lost_row(std::int64_t timestamp_ns) {
  const std::int64_t row = (timestamp_ns + 5'000'000) / 10'000'000;  // 100 Hz rows
  if (row < 1000) return false;
  const std::int64_t burst = row / 500, into = row % 500;
  const std::int64_t length = 10 + (burst * 7919) % 10;
  return into < length;
}

// Clipping at 5 rad/s; holds as on the held-out logger (gyro ~50 Hz, accelerometer ~25 Hz in
// 100 Hz rows); jitter of 1.5 ms σ at a 10 ms row interval; 5 % of rows written twice; bursts of
// lost rows (dropped by this test, lost_row()).
constexpr Trial kTrials[] = {
    {"clean", ""},
    {"gyro clipped at 5 rad/s", "[imu.gyro]\nrange = 5.0\n"},
    {"held (gyro 1/2, accel 1/4, mag 1/4)", "[imu.gyro]\nhold = 2\n[imu.accel]\nhold = 4\n[imu.mag]\nhold = 4\n"},
    {"timing jitter 1.5 ms", "timestamp_jitter = 0.0015\n"},
    {"duplicated rows 5 %", "duplicate_rows = 0.05\n"},
    {"rows lost 0.10-0.19 s every 5 s", "", true},
};

struct Score {
  double total_deg = 0.0;        // 9D RMSE of the total angle
  double inclination_deg = 0.0;  // 6D RMSE of the inclination
  TrackerCounters counters;
  std::uint64_t saturated_rows = 0;
  std::uint64_t held_rows = 0;
};

sim::Scenario scenario(const Trial& trial) {
  const std::string text = std::string(*sim::builtin_scenario_toml("wobble")) + kImu + trial.imu_keys;
  sim::Scenario sc = sim::parse_scenario(text, std::string("imperfect:") + trial.name);
  for (sim::TorqueSpec& t : sc.torques) t.torque_N_m *= kTorqueScale;
  sc.duration_ns = kDuration_ns;
  return sc;
}

/// RMSE from 10 s on, of the total angle (with the magnetometer) or of the inclination (without).
double run(const Trial& trial, const std::string& filter, bool with_mag, Score* score) {
  sim::Simulation simulation(scenario(trial));
  TrackerConfig config;
  config.filter = filter;
  Tracker tracker(config);
  double sum = 0.0;
  std::size_t n = 0;
  std::optional<Vec3> last_raw_accel;
  Vec3 last_accel = Vec3::Zero();
  while (auto row = simulation.advance_to_next_imu_row()) {
    ImuSample& s = row->sample;
    if (trial.rows_lost && lost_row(s.timestamp_ns)) continue;
    const double t_s = static_cast<double>(s.timestamp_ns) * 1e-9;
    // A swing: ±1.5 m/s² horizontal at 0.9 Hz in the world frame, seen in the body, added to each
    // new accelerometer reading (a held reading repeats the swing it was taken with).
    if (s.accel_m_s2) {
      if (!last_raw_accel || *s.accel_m_s2 != *last_raw_accel) {
        last_raw_accel = *s.accel_m_s2;
        const Vec3 kinetic_world(1.5 * std::sin(2 * std::numbers::pi * 0.9 * t_s),
                                 1.0 * std::cos(2 * std::numbers::pi * 0.9 * t_s), 0.0);
        last_accel = *s.accel_m_s2 + row->q_world_body_true.conjugate() * kinetic_world;
      }
      s.accel_m_s2 = last_accel;
    }
    if (!with_mag) s.mag_uT.reset();
    const auto e = tracker.update(s);
    if (!e) continue;
    if (score) {
      if (e->status & kStatusSaturated) ++score->saturated_rows;
      if (e->status & kStatusHeld) ++score->held_rows;
    }
    if (t_s < 10.0) continue;
    const OrientationError err = orientation_error(e->q_world_body, row->q_world_body_true);
    const double a = with_mag ? err.total_rad : err.inclination_rad;
    sum += a * a;
    ++n;
  }
  if (score) score->counters = tracker.counters();
  return n ? std::sqrt(sum / static_cast<double>(n)) * kDeg : 0.0;
}

TEST(ImperfectSimulation, SimulatorProducesEachImperfection) {
  // Each key does what it says, read off the rows themselves.
  auto rows_of = [](const Trial& t) {
    sim::Simulation simulation(scenario(t));
    std::vector<ImuSample> rows;
    while (auto row = simulation.advance_to_next_imu_row()) {
      rows.push_back(row->sample);
      if (rows.size() == 3000) break;
    }
    return rows;
  };
  const auto clipped = rows_of(kTrials[1]);
  double max_rate = 0.0;
  std::size_t pinned = 0;
  for (const auto& r : clipped) {
    max_rate = std::max(max_rate, r.gyro_rad_s.cwiseAbs().maxCoeff());
    if (r.gyro_rad_s.cwiseAbs().maxCoeff() == 5.0) ++pinned;
  }
  EXPECT_EQ(max_rate, 5.0);
  EXPECT_GT(pinned, 30u);
  const auto held = rows_of(kTrials[2]);
  std::size_t gyro_repeats = 0, accel_repeats = 0;
  for (std::size_t i = 1; i < held.size(); ++i) {
    if (held[i].gyro_rad_s == held[i - 1].gyro_rad_s) ++gyro_repeats;
    if (*held[i].accel_m_s2 == *held[i - 1].accel_m_s2) ++accel_repeats;
  }
  EXPECT_EQ(gyro_repeats, held.size() / 2);  // new readings on rows 0, 2, 4, …
  EXPECT_EQ(accel_repeats, held.size() - 1 - (held.size() - 1) / 4);
  const auto duplicated = rows_of(kTrials[4]);
  std::size_t same_time = 0;
  for (std::size_t i = 1; i < duplicated.size(); ++i)
    if (duplicated[i].timestamp_ns == duplicated[i - 1].timestamp_ns) {
      ++same_time;
      EXPECT_EQ(duplicated[i].gyro_rad_s, duplicated[i - 1].gyro_rad_s);
    }
  EXPECT_NEAR(static_cast<double>(same_time) / static_cast<double>(duplicated.size()), 0.05, 0.015);
  const auto jittered = rows_of(kTrials[3]);
  double sum2 = 0.0;
  for (std::size_t i = 1; i < jittered.size(); ++i) {
    const double dt = static_cast<double>(jittered[i].timestamp_ns - jittered[i - 1].timestamp_ns) * 1e-9 - 0.01;
    sum2 += dt * dt;
  }
  // The difference of two independent jitters: σ √2.
  EXPECT_NEAR(std::sqrt(sum2 / static_cast<double>(jittered.size() - 1)), 0.0015 * std::sqrt(2.0), 0.0003);
}

TEST(ImperfectSimulation, LayeredErrorStaysWithinTwentyPercentOfTheCleanTrial) {
  std::printf("%-40s %10s %10s %10s %10s\n", "trial (RMSE deg)", "layered 9D", "layered 6D", "compl 9D",
              "compl 6D");
  double clean_9d = 0.0, clean_6d = 0.0;
  for (const Trial& trial : kTrials) {
    Score score;
    const double l9 = run(trial, "layered", true, &score);
    const double l6 = run(trial, "layered", false, nullptr);
    const double c9 = run(trial, "complementary", true, nullptr);
    const double c6 = run(trial, "complementary", false, nullptr);
    std::printf("%-40s %10.3f %10.3f %10.3f %10.3f\n", trial.name, l9, l6, c9, c6);
    const TrackerCounters& c = score.counters;
    std::printf("  saturated rows %llu (gyro %llu), held rows %llu (gyro/accel/mag %llu/%llu/%llu), "
                "duplicate time %llu, long steps %llu\n",
                static_cast<unsigned long long>(score.saturated_rows),
                static_cast<unsigned long long>(c.gyro_saturated),
                static_cast<unsigned long long>(score.held_rows), static_cast<unsigned long long>(c.gyro_held),
                static_cast<unsigned long long>(c.accel_held), static_cast<unsigned long long>(c.mag_held),
                static_cast<unsigned long long>(c.dropped_duplicate_time),
                static_cast<unsigned long long>(c.long_steps));
    if (std::string(trial.name) == "clean") {
      clean_9d = l9;
      clean_6d = l6;
      EXPECT_EQ(c.gyro_saturated + c.gyro_held + c.accel_held + c.mag_held + c.dropped_duplicate_time, 0u);
      continue;
    }
    SCOPED_TRACE(trial.name);
    if (c.gyro_saturated > 0) {
      // What the gyro did not see above its rail is seen only by gravity and the field: the bridge
      // laid along the path, the catch-up and the guess inside open clips bring the error down
      // from 6.98° (9D) and 4.08° (6D) with none of them to 1.37° and 1.00°. Without the guess
      // 2.39° and 1.68°: during a clip (15 % of the rows here) the estimate lagged by what the
      // rail hides until the clip closed (5.2° RMS on those rows); with the guess added to the
      // published orientation only, 1.53° and 1.12° (2.4° on the clipped rows, 1.3° on the rest:
      // the readings during the clip corrected an orientation that lacked the whole excess, and
      // the tilt low-pass kept that); with the guess in the inertial path, as now, 1.29° and 0.94°
      // (2.0° on the clipped rows), 1.37° and 1.00° since the low-pass passes a change of its
      // coefficients without a transient (butterworth_lowpass.hpp: the old switch into the
      // catch-up made the low-pass forget part of what it held, which helped here, and the
      // jittered trial loses 0.03°).
      // With the heading catching up at 5 s instead of 1 s, 2.78° in 9D; with the bridge laid at
      // the clip's end, 4.0° and 2.6°. Still about twice the clean trial's: a perfect guess and
      // bridge (the clean trial's readings laid in their place) leave 0.93° and 0.94° on those
      // rows, the catch-up and the bias held still during clips the rest. Bounds with some margin
      // (the guess only at the output fails them).
      EXPECT_LE(l9, 1.45);
      EXPECT_LE(l6, 1.08);
      EXPECT_LT(l9, c9);
      // The complementary filter bridges and guesses the same way: 7.74° and 4.44° without,
      // 2.82° and 1.21° with (coning integrator), 2.50° and 0.89° with the exponential default.
      EXPECT_LE(c9, 2.9);
      EXPECT_LE(c6, 1.05);
      continue;
    }
    if (trial.rows_lost) {
      // Each burst of lost rows is a long step (input_guard.hpp): its rotation is bridged from the
      // readings at its ends (bridge_lost_rows: the parabola leaving the reading before with the
      // slope of the two before it and meeting the reading after; replaced by the Hermite cubic
      // once the next reading gives the slope at the end), and the readings after it stand for
      // one interval: 0.47° and 0.23° (complementary 0.68°, 0.36°); with the parabola alone 0.58°
      // and 0.39° (0.86°, 0.51°); with the mean of the two end readings over the step 2.48° and
      // 2.16° (2.56°, 2.45°). On the same wobble with other burst lengths (0.10–0.19 s every 5 s):
      // as gaps (not integrated, the rule before) 40.8° and 11.6° (complementary 27.7°, 5.3°);
      // integrated with the rate at their end and the readings standing for the whole step, 11.3°
      // and 5.7°; with the mean of the end readings, 2.36° and 1.85°.
      EXPECT_EQ(c.gaps, 0u);
      EXPECT_GE(c.long_steps, 20u);
      EXPECT_LE(l9, 0.6);
      EXPECT_LE(l6, 0.35);
      EXPECT_LE(c9, 0.9);
      EXPECT_LE(c6, 0.5);
      continue;
    }
    if (c.gyro_held > 0) {
      // The complementary filter integrates a new gyro reading over the time since the last one
      // and predicts the held rows from it: 3.88° and 2.41° when it integrated every row's
      // repeat, 2.63° and 1.59° with that (coning integrator; clean 1.37° and 0.84°), 0.98° and
      // 0.36° with the exponential default (clean 0.67° and 0.29°).
      EXPECT_LE(c9, 1.2);
      EXPECT_LE(c6, 0.45);
    }
    EXPECT_LE(l9, 1.2 * clean_9d);
    EXPECT_LE(l6, 1.2 * clean_6d);
  }
}

// The clean and the clipped trial row by row (the noise streams are the same; the clamp comes
// last), with the clipped axes read off the rail.
struct ClippedPair {
  sim::Simulation clean{scenario(kTrials[0])};
  sim::Simulation clipped{scenario(kTrials[1])};
  double t_s = 0.0, dt_s = 0.0;
  Vec3 true_rad_s = Vec3::Zero(), read_rad_s = Vec3::Zero();
  unsigned axes = 0;

  bool next() {
    const auto a = clean.advance_to_next_imu_row();
    const auto b = clipped.advance_to_next_imu_row();
    if (!a || !b || a->sample.timestamp_ns != b->sample.timestamp_ns) return false;
    const double t = static_cast<double>(a->sample.timestamp_ns) * 1e-9;
    dt_s = t - t_s;
    t_s = t;
    true_rad_s = a->sample.gyro_rad_s;
    read_rad_s = b->sample.gyro_rad_s;
    axes = 0;
    for (int i = 0; i < 3; ++i)
      if (std::abs(read_rad_s(i)) == 5.0) axes |= 1u << i;
    return true;
  }
};

TEST(ImperfectSimulation, ClipBridgeRecoversMostOfTheMissedRotation) {
  // The same trial clipped and not (the noise streams are the same; the clamp comes last), so the
  // rotation the clip hid is known reading by reading: the bridge must recover most of it.
  ClippedPair rows;
  ClipBridge bridge;
  Vec3 missed_rad = Vec3::Zero(), bridged_rad = Vec3::Zero();
  double sum_missed2 = 0.0, sum_error2 = 0.0;
  int clips = 0;
  while (rows.next()) {
    missed_rad += (rows.true_rad_s - rows.read_rad_s) * rows.dt_s;
    bridged_rad += bridge.update(rows.read_rad_s, rows.dt_s, rows.axes, Quat::Identity(), Quat::Identity()).missed_rad;
    if (!bridge.active() && !missed_rad.isZero()) {
      ++clips;
      sum_missed2 += missed_rad.squaredNorm();
      sum_error2 += (bridged_rad - missed_rad).squaredNorm();
      missed_rad.setZero();
      bridged_rad.setZero();
    }
  }
  ASSERT_GT(clips, 50);
  const double missed_rms = std::sqrt(sum_missed2 / clips), error_rms = std::sqrt(sum_error2 / clips);
  std::printf("%d clips: missed rotation RMS %.4f rad, after the bridge %.4f rad\n", clips, missed_rms, error_rms);
  EXPECT_GT(missed_rms, 0.05);
  EXPECT_LT(error_rms, 0.15 * missed_rms);
}

TEST(ClipBridgePrediction, APeakLikeTheOnesBeforeIsPredictedInsideTheClip) {
  // x swings as 6 cos(2π · 0.5 t) rad/s through rails at ±5 (100 Hz): every clip is the same
  // peak, 0.373 s long and 0.249 rad above the rail (2/3 · 1 rad/s · 0.373 s for its parabola; the
  // cosine's own area, integrated below, is what is compared). Until three peaks are bridged
  // there is no prediction; from then on, the prediction inside a clip is the area the rail has
  // hidden so far, to a few percent (the cosine is a parabola near its top to 3 %).
  ClipBridge bridge;
  constexpr double kDt = 0.01, kRail = 5.0;
  double hidden_rad = 0.0;  // the true area above the rail since this clip began
  int clips = 0, checked = 0;
  double worst_relative = 0.0;
  bool was_clipped = false;
  for (int k = 1; k <= 1200; ++k) {
    const double t = k * kDt;
    // The reading is the interval mean of the rate over (t − dt, t]: the cosine's exact integral.
    const double w = 2.0 * std::numbers::pi * 0.5;
    const double mean = 6.0 * (std::sin(w * t) - std::sin(w * (t - kDt))) / (w * kDt);
    const bool clipped = std::abs(mean) >= kRail;
    const double read = std::clamp(mean, -kRail, kRail);
    if (clipped && !was_clipped) {
      ++clips;
      hidden_rad = 0.0;
    }
    if (clipped) hidden_rad += (mean - read) * kDt;
    bridge.update(Vec3(read, 0.0, 0.0), kDt, clipped ? 1u : 0u, Quat::Identity(), Quat::Identity());
    const double predicted_rad = bridge.predicted_missed_rad().x();
    if (clips <= 3 && clipped) {
      EXPECT_EQ(predicted_rad, 0.0) << "no peak learnt yet, clip " << clips;
    }
    if (clips > 4 && clipped && std::abs(hidden_rad) > 0.05) {
      ++checked;
      worst_relative = std::max(worst_relative, std::abs(predicted_rad - hidden_rad) / std::abs(hidden_rad));
    }
    was_clipped = clipped;
  }
  std::printf("%d clips, %d readings checked: worst relative error of the prediction %.3f\n", clips, checked, worst_relative);
  EXPECT_GE(clips, 12);  // 12 s of a 0.5 Hz swing: a peak and a trough a period
  EXPECT_GT(checked, 40);
  EXPECT_LT(worst_relative, 0.15);
}

TEST(ClipBridgePrediction, TheGuessIsInThePathAndTheMeasuredPeakReplacesIt) {
  // The swing above about one axis, with the orientation chained through the bridge as the filter
  // does (each step from the bridge's last orientation). About one axis rotations add, so the
  // angle the bridge's path is off from the truth can be followed exactly. Inside a clip the
  // guess is in the path: off by much less than the rail has hidden. When the clip closes, what
  // the clip added to that offset is the measured peak's own error (missed_rad less the hidden
  // area), whatever the guess was along the way.
  ClipBridge bridge;
  constexpr double kDt = 0.01, kRail = 5.0;
  const double w = 2.0 * std::numbers::pi * 0.5;
  Quat q = Quat::Identity();
  double true_angle_rad = 0.0, hidden_rad = 0.0, offset_at_entry_rad = 0.0;
  const auto offset_rad = [&](const Quat& qq) { return 2.0 * std::atan2(qq.x(), qq.w()) - true_angle_rad; };
  bool was_clipped = false;
  int clips_closed = 0, guessed_readings = 0;
  for (int k = 1; k <= 1200; ++k) {
    const double t = k * kDt;
    const double mean = 6.0 * (std::sin(w * t) - std::sin(w * (t - kDt))) / (w * kDt);
    const bool clipped = std::abs(mean) >= kRail;
    const double read = std::clamp(mean, -kRail, kRail);
    if (clipped && !was_clipped && !bridge.active()) {
      hidden_rad = 0.0;
      offset_at_entry_rad = offset_rad(q);
    }
    if (clipped) hidden_rad += (mean - read) * kDt;
    true_angle_rad += mean * kDt;
    const Quat q_after = q * exp_rotation_vector(Vec3(read * kDt, 0.0, 0.0));
    const ClipBridgeUpdate u = bridge.update(Vec3(read, 0.0, 0.0), kDt, clipped ? 1u : 0u, q, q_after);
    q = u.q_inertial_body;
    if (clipped && bridge.predicted_missed_rad().x() != 0.0 && std::abs(hidden_rad) > 0.05) {
      ++guessed_readings;
      EXPECT_LT(std::abs(offset_rad(q) - offset_at_entry_rad), 0.15 * std::abs(hidden_rad)) << "t " << t;
    }
    if (u.missed_rad.x() != 0.0) {
      ++clips_closed;
      EXPECT_NEAR(offset_rad(q) - offset_at_entry_rad, u.missed_rad.x() - hidden_rad, 1e-9) << "t " << t;
    }
    was_clipped = clipped;
  }
  // 12 swings past a rail in 12 s; the first starts on the rail (no entry to measure), the last is
  // still open at the end.
  EXPECT_GE(clips_closed, 10);
  EXPECT_GT(guessed_readings, 40);
}

TEST(ClipBridgePrediction, SmallBesideTheBridgeForARateSittingAtTheRail) {
  // A spin just above full scale: the rate sits at the rail and its noise leaves it now and then,
  // closing clips the bridge takes for peaks (a reading or two long, or long ones between noisy
  // slopes). The bridge lays those peaks into the state when they close, with errors of 0.04 rad
  // per clip here (what the catch-up is for); the guess inside the clips, which touches only the
  // published orientation, must stay far below that: measured 0.0050 rad RMS over the clipped
  // readings, where the rotation the rail hides is 0.0027 rad (the guess is wrong here, and small).
  // (The built-in tumbling at its rail, ARateThatSitsAtTheRailIsHeldByTheCatchUp, is the end to end
  // check: there one long clip bridged as a peak of tiny curvature predicted several radians,
  // until kMinPeaksToPredict, kCurvatureSpread and kMaxAreaFactor.)
  ClipBridge bridge;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  constexpr double kDt = 0.01, kRail = 2.95;
  double hidden_rad = 0.0, clip_hidden_rad = 0.0, sum_without = 0.0, sum_with = 0.0, sum_laid = 0.0;
  int clipped_readings = 0, predicted_readings = 0, laid = 0;
  bool was_clipped = false;
  for (int k = 1; k <= 6000; ++k) {
    const double rate = 2.98 + noise(rng);
    const bool clipped = rate >= kRail;
    if (clipped && !was_clipped) {
      clip_hidden_rad = 0.0;
      hidden_rad = 0.0;
    }
    if (clipped) hidden_rad += (rate - kRail) * kDt;
    if (clipped) clip_hidden_rad = hidden_rad;
    const double laid_rad =
        bridge.update(Vec3(std::min(rate, kRail), 0.0, 0.0), kDt, clipped ? 1u : 0u, Quat::Identity(), Quat::Identity())
            .missed_rad.x();
    if (laid_rad != 0.0) {
      sum_laid += (laid_rad - clip_hidden_rad) * (laid_rad - clip_hidden_rad);
      ++laid;
    }
    if (clipped) {
      const double predicted_rad = bridge.predicted_missed_rad().x();
      sum_without += hidden_rad * hidden_rad;
      sum_with += (hidden_rad - predicted_rad) * (hidden_rad - predicted_rad);
      ++clipped_readings;
      if (predicted_rad != 0.0) ++predicted_readings;
    }
    was_clipped = clipped;
  }
  const ClipAxisState& x = bridge.state().axes[0];
  const double rms_without = std::sqrt(sum_without / clipped_readings), rms_with = std::sqrt(sum_with / clipped_readings);
  std::printf("peaks bridged %d; %d of %d clipped readings predicted; hidden rotation RMS %.4f rad, left after the "
              "guess %.4f rad; %d clips bridged, error of what the bridge laid RMS %.4f rad\n",
              x.peaks, predicted_readings, clipped_readings, rms_without, rms_with, laid, std::sqrt(sum_laid / std::max(laid, 1)));
  EXPECT_EQ(x.peaks, kCurvatureMemory);  // peaks were bridged: the test does not pass vacuously
  ASSERT_GT(laid, 20);
  EXPECT_LT(rms_with, 0.25 * std::sqrt(sum_laid / laid));
  EXPECT_LT(rms_with, 0.01);
}

// The angle [rad] of the world-frame error a clip added: q_est = W q_true, and W does not change
// while the gyro reads the truth, so W_before⁻¹ W_after is what the clip (and its bridge) did.
double added_error_rad(const Quat& w_before, const Quat& w_after) {
  const Quat d = w_before.conjugate() * w_after;
  return 2.0 * std::asin(std::min(1.0, d.vec().norm()));
}

TEST(ImperfectSimulation, ClipBridgeLaysTheMissedRotationWhereTheBodyWas) {
  // The same pair of trials integrated in 3D: the clean gyro gives the true path, the clipped one
  // with its bridge the estimate. While one axis is pinned the body turns fast about the others, so
  // the missed rotation added at the clip's end about the body's axes there (the lumped bridge) is a
  // different rotation; laid along the path it is the right one, to the bridge's own accuracy.
  ClippedPair rows;
  ClipBridge bridge;
  Quat q_true = Quat::Identity(), q_path = Quat::Identity(), q_lumped = Quat::Identity(), q_raw = Quat::Identity();
  Quat w_path = Quat::Identity(), w_lumped = Quat::Identity(), w_raw = Quat::Identity();
  double sum_path2 = 0.0, sum_lumped2 = 0.0, sum_raw2 = 0.0;
  int clips = 0;
  bool was_active = false;
  while (rows.next()) {
    const unsigned axes = rows.axes;
    const Vec3 step_rad = rows.read_rad_s * rows.dt_s;
    q_true = (q_true * exp_rotation_vector(rows.true_rad_s * rows.dt_s)).normalized();
    const Quat q_path_before = q_path;
    q_path = (q_path * exp_rotation_vector(step_rad)).normalized();
    q_lumped = (q_lumped * exp_rotation_vector(step_rad)).normalized();
    q_raw = (q_raw * exp_rotation_vector(step_rad)).normalized();
    if (!was_active && axes != 0) {
      w_path = q_path * q_true.conjugate();
      w_lumped = q_lumped * q_true.conjugate();
      w_raw = q_raw * q_true.conjugate();
    }
    const ClipBridgeUpdate u = bridge.update(rows.read_rad_s, rows.dt_s, axes, q_path_before, q_path);
    q_path = u.q_inertial_body;
    if (!u.missed_rad.isZero()) q_lumped = q_lumped * exp_rotation_vector(u.missed_rad);
    was_active = was_active || axes != 0;
    if (was_active && !bridge.active()) {
      was_active = false;
      ++clips;
      const auto added = [&q_true](const Quat& w_before, const Quat& q) {
        const double e = added_error_rad(w_before, q * q_true.conjugate());
        return e * e;
      };
      sum_path2 += added(w_path, q_path);
      sum_lumped2 += added(w_lumped, q_lumped);
      sum_raw2 += added(w_raw, q_raw);
    }
  }
  ASSERT_GT(clips, 50);
  const double path_rms = std::sqrt(sum_path2 / clips), lumped_rms = std::sqrt(sum_lumped2 / clips),
               raw_rms = std::sqrt(sum_raw2 / clips);
  std::printf("%d clips, error added per clip (RMS): no bridge %.4f rad, lumped at the end %.4f rad, along the "
              "path %.4f rad\n",
              clips, raw_rms, lumped_rms, path_rms);
  EXPECT_GT(raw_rms, 0.05);
  EXPECT_LT(path_rms, 0.15 * raw_rms);
  EXPECT_GT(lumped_rms, 0.3 * raw_rms);  // what the path buys: the lumped bridge leaves half
}

TEST(ClipBridge, AClipDuringATurnAboutAnotherAxisIsLaidAlongTheTurn) {
  // ω = (6 − (t − 1)², 0, 3): x peaks through a rail at 5 between t = 0 and 2 while the body turns
  // about z at 3 rad/s, 6 rad (a turn and a bit) during the clip. The exact path integrates the
  // true rates; the bridged one the clipped rates and then the bridge. Laid along the path the end
  // orientation matches the truth to the bridge's O(dt) slopes; laid at once at the end, the 4/3
  // rad about x lands about the wrong axis.
  ClipBridge bridge;
  const double dt_s = 0.005;  // 400 readings in the clip, within kMaxClipSteps
  Quat q_true = Quat::Identity(), q = Quat::Identity(), q_lumped = Quat::Identity();
  for (int k = -100; k <= 520; ++k) {
    const double t = dt_s * (k + 0.5);  // the interval's middle: the rate over it to O(dt²)
    const Vec3 w(6.0 - (t - 1.0) * (t - 1.0), 0.0, 3.0);
    const bool clipped = w.x() >= 5.0;
    const Vec3 read(clipped ? 5.0 : w.x(), 0.0, 3.0);
    q_true = (q_true * exp_rotation_vector(w * dt_s)).normalized();
    const Quat before = q;
    q = (q * exp_rotation_vector(read * dt_s)).normalized();
    q_lumped = (q_lumped * exp_rotation_vector(read * dt_s)).normalized();
    const ClipBridgeUpdate u = bridge.update(read, k == -100 ? 0.0 : dt_s, clipped ? 1u : 0u, before, q);
    q = u.q_inertial_body;
    if (!u.missed_rad.isZero()) q_lumped = q_lumped * exp_rotation_vector(u.missed_rad);
  }
  EXPECT_FALSE(bridge.active());
  const auto angle = [&q_true](const Quat& est) { return added_error_rad(Quat::Identity(), est * q_true.conjugate()); };
  EXPECT_LT(angle(q), 0.01);
  EXPECT_GT(angle(q_lumped), 0.5);
}

TEST(ImperfectSimulation, ARateThatSitsAtTheRailIsHeldByTheCatchUp) {
  // The built-in tumbling spins at about 3 rad/s; a rail at 2.95 rad/s pins that axis on most rows
  // and its noise crosses the rail all the time, so no clip is a peak the bridge can lay: what holds
  // the estimate is gravity and the field catching up after every clip. Measured 19.1° 9D total
  // (18.8° with the heading catching up at 5 s instead of 1 s); with the heading alone catching up,
  // 25.8° (and 19.5° before the bridge was laid along the path).
  const std::string text = std::string(*sim::builtin_scenario_toml("tumbling")) + "\n[imu.gyro]\nrange = 2.95\n";
  sim::Scenario sc = sim::parse_scenario(text, "tumbling clipped");
  sc.duration_ns = 60'000'000'000;
  sim::Simulation simulation(sc);
  Tracker tracker(TrackerConfig{});
  double sum = 0.0;
  std::size_t n = 0, saturated = 0;
  while (auto row = simulation.advance_to_next_imu_row()) {
    const auto e = tracker.update(row->sample);
    if (!e) continue;
    if (e->status & kStatusSaturated) ++saturated;
    const double a = orientation_error(e->q_world_body, row->q_world_body_true).total_rad;
    sum += a * a;
    ++n;
  }
  ASSERT_GT(n, 0u);
  const double rmse_deg = std::sqrt(sum / static_cast<double>(n)) * kDeg;
  std::printf("tumbling clipped at 2.95 rad/s: %zu of %zu rows saturated, 9D total %.2f deg\n", saturated, n, rmse_deg);
  EXPECT_GT(saturated, n / 2);
  EXPECT_LT(rmse_deg, 22.0);
}

TEST(ClipBridge, AParabolicPeakIsBridgedExactly) {
  // ω = 6 − (t − 1)² on one axis, clipped at 5 between t = 0 and t = 2, sampled every 0.01 s: the
  // lines through the readings beside the clip have the slopes at its edges to O(dt), and the area
  // above the rail is ∫₀² (1 − (t − 1)²) dt = 4/3.
  ClipBridge bridge;
  double bridged = 0.0;
  for (int k = -50; k <= 260; ++k) {
    const double t = 0.01 * k;
    const double w = 6.0 - (t - 1.0) * (t - 1.0);
    const bool clipped = w >= 5.0;
    bridged += bridge.update(Vec3(clipped ? 5.0 : w, 0.0, 0.0), k == -50 ? 0.0 : 0.01, clipped ? 1u : 0u,
                             Quat::Identity(), Quat::Identity())
                   .missed_rad.x();
  }
  EXPECT_FALSE(bridge.active());
  EXPECT_NEAR(bridged, 4.0 / 3.0, 0.03);
}

}  // namespace
}  // namespace imud::fusion
