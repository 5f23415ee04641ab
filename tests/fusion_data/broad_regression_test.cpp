// The filters on BROAD trials, scored with BROAD's metric (metrics.hpp), against bounds a little above
// the scores they had when this test was written (see the table in the commit history): a change that
// makes a filter worse on real data fails here. The layered filter (the default) is checked on all
// nine trials, in 9D and 6D, and against VQF's published-defaults scores on the same trials. The metric itself is checked first
// against BROAD's definition, written out again below without Eigen's quaternion algebra.
#include "broad_data.hpp"  // tests/support
#include "imud/formats/euroc_csv.hpp"
#include "imud/fusion/field_lag.hpp"
#include "imud/fusion/metrics.hpp"
#include "imud/fusion/offline_smoother.hpp"
#include "imud/fusion/tracker.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

namespace imud::fusion {
namespace {

using test::kBroadDir;

struct Trial {
  std::vector<StampedOrientation> truth;
  std::vector<TimeRange> ranges;
  std::string imu_path;
};

std::optional<Trial> load_trial(const std::string& name) {
  Trial t;
  t.imu_path = test::broad_file(name, ".imu.csv");
  for (const char* suffix : {".imu.csv", ".truth.tum", ".movement.csv"})
    if (!std::filesystem::exists(test::broad_file(name, suffix))) return std::nullopt;
  t.truth = test::read_broad_truth(name);
  t.ranges = test::read_broad_movement(name);
  return t;
}

/// Runs the tracker over the trial's samples up to `until_ns` (all when nullopt).
std::vector<StampedOrientation> run_tracker(const Trial& trial, const TrackerConfig& config,
                                            std::optional<std::int64_t> until_ns = std::nullopt) {
  Tracker tracker(config);
  formats::EurocCsvReader reader(trial.imu_path);
  std::vector<StampedOrientation> out;
  ImuSample sample;
  while (reader.next(sample)) {
    if (until_ns && sample.timestamp_ns > *until_ns) break;
    if (const auto e = tracker.update(sample)) out.push_back({e->timestamp_ns, e->q_world_body});
  }
  return out;
}

// BROAD's metric as broad_utils.py states it, on plain [w, x, y, z] arrays: e = q_est ⊗ q_truth⁻¹
// (unit quaternions, so the inverse is the conjugate), total 2 acos|e_w|, heading 2 atan|e_z / e_w|,
// inclination 2 acos √(e_w² + e_z²).
using Wxyz = std::array<double, 4>;
Wxyz unit(const Wxyz& q) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  return {q[0] / n, q[1] / n, q[2] / n, q[3] / n};
}
Wxyz hamilton(const Wxyz& a, const Wxyz& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
          a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}
std::array<double, 3> broad_errors_rad(const Wxyz& est, const Wxyz& truth) {
  const Wxyz t = unit(truth);
  const Wxyz e = hamilton(unit(est), {t[0], -t[1], -t[2], -t[3]});
  const double w = std::min(1.0, std::abs(e[0]));
  return {2.0 * std::acos(w), 2.0 * std::atan(std::abs(e[3] / e[0])),
          2.0 * std::acos(std::min(1.0, std::sqrt(e[0] * e[0] + e[3] * e[3])))};
}

TEST(BroadRegression, MetricMatchesBroadDefinitionOnTrialRows) {
  const auto trial = load_trial("02_undisturbed_slow_rotation_B");
  ASSERT_TRUE(trial) << "BROAD trial 02 not found under " << kBroadDir;
  const auto estimate = run_tracker(*trial, TrackerConfig{}, 60'000'000'000);
  int checked = 0;
  for (std::size_t k = 0; k < estimate.size() && k < trial->truth.size(); k += 1999) {
    const Quat& qe = estimate[k].q_world_body;
    const Quat& qt = trial->truth[k].q_world_body;
    ASSERT_EQ(estimate[k].timestamp_ns, trial->truth[k].timestamp_ns);
    if (!qt.coeffs().allFinite()) continue;
    const auto expected = broad_errors_rad({qe.w(), qe.x(), qe.y(), qe.z()}, {qt.w(), qt.x(), qt.y(), qt.z()});
    const OrientationError got = orientation_error(qe, qt);
    EXPECT_NEAR(got.total_rad, expected[0], 1e-9) << k;
    EXPECT_NEAR(got.heading_rad, expected[1], 1e-9) << k;
    EXPECT_NEAR(got.inclination_rad, expected[2], 1e-9) << k;
    ++checked;
  }
  EXPECT_GE(checked, 5);
}

struct Scores {
  double total_deg, heading_deg, inclination_deg;
};

Scores score(const Trial& trial, const std::vector<StampedOrientation>& estimate) {
  const TrajectoryErrors r = compare_trajectories(estimate, trial.truth, trial.ranges, 1'000'000);
  EXPECT_GT(r.matched, 1000u);
  return {r.total_rmse_deg, r.heading_rmse_deg, r.inclination_rmse_deg};
}

TEST(BroadRegression, SlowRotationTrial02) {
  const auto trial = load_trial("02_undisturbed_slow_rotation_B");
  ASSERT_TRUE(trial) << "BROAD trial 02 not found under " << kBroadDir;
  TrackerConfig complementary;
  complementary.filter = "complementary";
  const Scores s = score(*trial, run_tracker(*trial, complementary));
  // At the time of writing: 1.08 / 0.99 / 0.42 (the full trial, as in the BROAD table; 1.149 /
  // 1.018 / 0.535 with the coning integrator, the default before the exponential).
  EXPECT_LT(s.total_deg, 1.3);
  EXPECT_LT(s.heading_deg, 1.15);
  EXPECT_LT(s.inclination_deg, 0.6);
}

TEST(BroadRegression, FastTranslationTrial16WithAccelRejection) {
  // The first 80 s (the movement starts at 35 s): vigorous translation, with the accelerometer
  // rejection on, which once let the low-pass drift off gravity here (tens of degrees).
  const auto trial = load_trial("16_undisturbed_fast_translation_B");
  ASSERT_TRUE(trial) << "BROAD trial 16 not found under " << kBroadDir;
  TrackerConfig config;
  config.filter = "complementary";
  config.complementary.accel_rejection_m_s2 = 5.0;
  const Scores s = score(*trial, run_tracker(*trial, config, 80'000'000'000));
  std::printf("trial 16 (to 80 s, rejection 5 m/s^2): total %.3f heading %.3f inclination %.3f deg\n",
              s.total_deg, s.heading_deg, s.inclination_deg);
  // At the time of writing: 1.207 / 0.582 / 1.057 (1.403 / 0.665 / 1.236 with the coning
  // integrator).
  EXPECT_LT(s.total_deg, 1.6);
  EXPECT_LT(s.heading_deg, 0.8);
  EXPECT_LT(s.inclination_deg, 1.4);
}

struct LayeredExpectation {
  const char* trial;
  // Scores at the time of writing (9D total, heading, inclination; 6D inclination), degrees.
  double total, heading, inclination, inclination_6d;
  // VQF with its defaults on the same trial (9D total), from issue 8.
  double vqf_total;
};

constexpr LayeredExpectation kLayered[] = {
    {"02_undisturbed_slow_rotation_B", 1.347, 1.291, 0.383, 0.383, 1.38},
    {"07_undisturbed_fast_rotation_B", 1.571, 1.210, 1.001, 1.001, 1.75},
    {"09_undisturbed_fast_rotation_with_breaks_B", 1.318, 0.987, 0.874, 0.874, 1.49},
    {"11_undisturbed_slow_translation_B", 0.871, 0.789, 0.370, 0.370, 0.90},
    {"16_undisturbed_fast_translation_B", 0.717, 0.497, 0.517, 0.517, 0.74},
    {"25_disturbed_tapping_B", 1.646, 1.600, 0.385, 0.390, 1.62},
    {"27_disturbed_phone_vibration_B", 6.677, 6.665, 0.405, 0.400, 6.73},
    {"30_disturbed_stationary_magnet_C", 2.210, 1.979, 0.984, 0.984, 2.57},
    {"33_disturbed_attached_magnet_2cm", 1.750, 1.683, 0.478, 0.478, 3.75},
};

std::vector<StampedOrientation> run_without_mag(const Trial& trial, const TrackerConfig& config) {
  Tracker tracker(config);
  formats::EurocCsvReader reader(trial.imu_path);
  std::vector<StampedOrientation> out;
  ImuSample sample;
  while (reader.next(sample)) {
    sample.mag_uT.reset();
    if (const auto e = tracker.update(sample)) out.push_back({e->timestamp_ns, e->q_world_body});
  }
  return out;
}

TEST(BroadRegression, LayeredFilterOnAllNineTrials) {
  TrackerConfig config;
  config.filter = "layered";
  double sum_total = 0.0, sum_inclination = 0.0, sum_inclination_6d = 0.0;
  int trials = 0;
  for (const LayeredExpectation& x : kLayered) {
    const auto trial = load_trial(x.trial);
    ASSERT_TRUE(trial) << "BROAD trial " << x.trial << " not found under " << kBroadDir;
    const Scores s = score(*trial, run_tracker(*trial, config));
    const Scores s6 = score(*trial, run_without_mag(*trial, config));
    // 3 % (at least 0.02°) above the scores at the time of writing.
    const auto bound = [](double v) { return std::max(v * 1.03, v + 0.02); };
    EXPECT_LT(s.total_deg, bound(x.total)) << x.trial;
    EXPECT_LT(s.heading_deg, bound(x.heading)) << x.trial;
    EXPECT_LT(s.inclination_deg, bound(x.inclination)) << x.trial;
    EXPECT_LT(s6.inclination_deg, bound(x.inclination_6d)) << x.trial;
    // Issue 8: no trial worse than VQF's by more than 10 %.
    EXPECT_LT(s.total_deg, 1.1 * x.vqf_total) << x.trial;
    std::printf("%-44s 9D total %.3f heading %.3f inclination %.3f, 6D inclination %.3f deg\n", x.trial,
                s.total_deg, s.heading_deg, s.inclination_deg, s6.inclination_deg);
    sum_total += s.total_deg;
    sum_inclination += s.inclination_deg;
    sum_inclination_6d += s6.inclination_deg;
    ++trials;
  }
  std::printf("mean: 9D total %.3f inclination %.3f, 6D inclination %.3f deg\n", sum_total / trials,
              sum_inclination / trials, sum_inclination_6d / trials);
  // Means at the time of writing: 2.022 total, 0.600 inclination (VQF: 2.33, 0.65).
  EXPECT_LT(sum_total / trials, 2.05);
  EXPECT_LT(sum_inclination / trials, 0.62);
  EXPECT_LT(sum_inclination_6d / trials, 0.62);
}

/// `field_lag_rows`: the magnetometer's lag the smoother measured (field_lag.hpp), over every row.
std::vector<StampedOrientation> run_offline(const Trial& trial, bool with_mag, double* field_lag_rows = nullptr) {
  formats::EurocCsvReader reader(trial.imu_path);
  std::vector<ImuSample> samples;
  ImuSample sample;
  while (reader.next(sample)) {
    if (!with_mag) sample.mag_uT.reset();
    samples.push_back(sample);
  }
  if (field_lag_rows) {
    std::vector<std::uint32_t> rows(samples.size());
    for (std::size_t k = 0; k < rows.size(); ++k) rows[k] = static_cast<std::uint32_t>(k);
    *field_lag_rows = estimate_field_lag_rows(samples, rows, OfflineParams{}.max_field_lag_s);
  }
  std::vector<StampedOrientation> out;
  for (const Estimate& e : smooth_offline(samples, OfflineParams{})) out.push_back({e.timestamp_ns, e.q_world_body});
  return out;
}

TEST(BroadRegression, OfflineSmootherMeansAsInTheReadme) {
  // The README's offline table (9D total, heading, inclination; 6D inclination, means over the nine
  // trials): a change that makes the smoother worse by 3 % fails here.
  constexpr double kTotal = 1.799, kHeading = 1.638, kInclination = 0.544, kInclination6d = 0.544;
  double sum_total = 0.0, sum_heading = 0.0, sum_inclination = 0.0, sum_inclination_6d = 0.0;
  int trials = 0;
  for (const LayeredExpectation& x : kLayered) {
    const auto trial = load_trial(x.trial);
    ASSERT_TRUE(trial) << "BROAD trial " << x.trial << " not found under " << kBroadDir;
    double lag_rows = 0.0;
    const Scores s = score(*trial, run_offline(*trial, true, &lag_rows));
    const Scores s6 = score(*trial, run_offline(*trial, false));
    std::printf("%s offline: total %.3f heading %.3f inclination %.3f, 6D inclination %.3f deg (field %.2f rows late)\n",
                x.trial, s.total_deg, s.heading_deg, s.inclination_deg, s6.inclination_deg, lag_rows);
    sum_total += s.total_deg;
    sum_heading += s.heading_deg;
    sum_inclination += s.inclination_deg;
    sum_inclination_6d += s6.inclination_deg;
    ++trials;
  }
  const double n = trials;
  std::printf("mean offline: total %.3f heading %.3f inclination %.3f, 6D inclination %.3f deg\n",
              sum_total / n, sum_heading / n, sum_inclination / n, sum_inclination_6d / n);
  EXPECT_LT(sum_total / n, 1.03 * kTotal);
  EXPECT_LT(sum_heading / n, 1.03 * kHeading);
  EXPECT_LT(sum_inclination / n, 1.03 * kInclination);
  EXPECT_LT(sum_inclination_6d / n, 1.03 * kInclination6d);
}

}  // namespace
}  // namespace imud::fusion
