// The tracker's online magnetometer calibration (fusion/online_mag_calibration.hpp) on BROAD with a
// known hard and soft iron added (known_distortion.hpp), starting from no calibration at all.
//
// Scored over the movement phases from 60 s after the trial's movement starts on (every trial first
// rests for 30–46 s, where there is nothing to learn from; the score from 60 s after the first sample
// is printed too), the estimate's time to become ready and the heading's to settle, against the same
// score of the undistorted trial. Columns: undistorted, distorted with no calibration, distorted
// with the batch fit of trial 02 (`imuctl calibrate mag`, distorted_broad_test.cpp), distorted with
// the online estimate. The recovered h is compared with the true one (the added h_t; BROAD's own
// readings carry a further ~0.4 µT, distorted_broad_test.cpp), and S with the true S up to scale
// (the online estimate keeps trace S = 3: a rotation-only measurement cannot see S's scale).
#include "broad_trial.hpp"
#include "known_distortion.hpp"

#include "imud/calib/mag_calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace imud::calib {
namespace {

using test::BroadTrial;
using test::KnownDistortion;

constexpr unsigned kSeed = 2201;  // the seed distorted_broad_test.cpp scores with
constexpr std::int64_t kSettle_ns = 60'000'000'000;

struct TrialRun {
  double total_rmse_deg = 0.0;             // movement phases from 60 s after movement starts
  double total_from_trial_start_deg = 0.0;  // movement phases from 60 s after the first sample
  std::optional<fusion::OnlineMagState> online;
  fusion::OnlineMagCounters counters;
  double ready_after_s = -1.0;  // since movement started, when the estimate became ready; -1: never
};

/// The movement ranges from `start_ns` on.
std::vector<fusion::TimeRange> from(const BroadTrial& t, std::int64_t start_ns) {
  std::vector<fusion::TimeRange> out;
  for (fusion::TimeRange r : t.ranges) {
    if (r.end_ns <= start_ns) continue;
    r.start_ns = std::max(r.start_ns, start_ns);
    out.push_back(r);
  }
  return out;
}

TrialRun run(const BroadTrial& t, const fusion::TrackerConfig& config, const KnownDistortion* d) {
  fusion::Tracker tracker(config);
  std::vector<fusion::StampedOrientation> estimate;
  estimate.reserve(t.samples.size());
  TrialRun r;
  const std::int64_t moving_ns = t.ranges.front().start_ns;
  for (fusion::ImuSample s : t.samples) {
    if (d && s.mag_uT) s.mag_uT = d->distort(*s.mag_uT);
    if (const auto e = tracker.update(s)) estimate.push_back({e->timestamp_ns, e->q_world_body});
    if (r.ready_after_s < 0 && tracker.online_mag() && tracker.online_mag()->ready())
      r.ready_after_s = 1e-9 * static_cast<double>(s.timestamp_ns - moving_ns);
  }
  r.total_rmse_deg = fusion::compare_trajectories(estimate, t.truth, from(t, moving_ns + kSettle_ns), 1'000'000).total_rmse_deg;
  r.total_from_trial_start_deg =
      fusion::compare_trajectories(estimate, t.truth, from(t, t.samples.front().timestamp_ns + kSettle_ns), 1'000'000)
          .total_rmse_deg;
  if (tracker.online_mag()) {
    r.online = tracker.online_mag()->state();
    r.counters = tracker.online_mag()->counters();
  }
  return r;
}

fusion::SensorCalibration as_stage(const MagCalibration& c) {
  fusion::SensorCalibration s;
  s.mag_hard_iron_uT = c.hard_iron_uT;
  s.mag_soft_iron = c.soft_iron;
  return s;
}

// Measured (g++ 12, RelWithDebInfo), degrees; the bounds below are these plus 10 % and 0.1°. The
// mean is 2.89° against the undistorted 2.03°: not within 10 %. Trial 30's stationary magnet bends
// the field across the workspace and the estimate takes 2.2 µT of that in (9.2° against 2.7°); 11,
// 25 and 27 turn little or slowly, and the estimate is ready only after 37–42 s there.
struct Expected {
  const char* trial;
  double online_deg;  // the online column
  double h_error_uT;  // against the added h
};
constexpr Expected kExpected[] = {
    {"02_undisturbed_slow_rotation_B", 1.400, 0.351},
    {"07_undisturbed_fast_rotation_B", 1.477, 3.566},
    {"09_undisturbed_fast_rotation_with_breaks_B", 1.398, 0.692},
    {"11_undisturbed_slow_translation_B", 3.045, 7.661},
    {"16_undisturbed_fast_translation_B", 0.720, 5.875},
    {"25_disturbed_tapping_B", 3.024, 3.848},
    {"27_disturbed_phone_vibration_B", 4.103, 2.712},
    {"30_disturbed_stationary_magnet_C", 9.207, 2.176},
    // A magnet attached to the device for its first minute of movement: learnt as a hard iron
    // (which it is while attached), relearnt once it is taken off.
    {"33_disturbed_attached_magnet_2cm", 1.662, 1.023},
};
constexpr double kMeanOnline_deg = 2.893;

TEST(OnlineMagBroad, FromNoCalibration) {
  const KnownDistortion d(kSeed);
  // The batch column: the fit of distorted trial 02, as distorted_broad_test.cpp makes it.
  const BroadTrial fit_trial = test::load_broad_trial("02_undisturbed_slow_rotation_B");
  std::vector<Eigen::Vector3d> readings;
  for (const auto& s : fit_trial.samples)
    if (s.mag_uT) readings.push_back(d.distort(*s.mag_uT));
  const auto batch = fit_mag_calibration(readings, {});
  ASSERT_TRUE(batch.calibration) << batch.error;

  fusion::TrackerConfig plain;
  fusion::TrackerConfig batch_config;
  batch_config.calibration = as_stage(*batch.calibration);
  fusion::TrackerConfig online;
  online.online_mag.enabled = true;
  const Eigen::Matrix3d s_true = d.soft_iron * (3.0 / d.soft_iron.trace());

  std::printf("true h [%.2f %.2f %.2f] uT (|h| %.2f)\n", d.hard_iron_uT.x(), d.hard_iron_uT.y(), d.hard_iron_uT.z(),
              d.hard_iron_uT.norm());
  std::printf("%-44s %8s %8s %8s %8s %7s %8s %7s  %s\n", "9D total RMSE [deg], 60 s after moving", "undist",
              "distort", "batch", "online", "ready_s", "h_err_uT", "S_err_%", "learnt h [uT]; pairs used/gated");
  double sum[4] = {0, 0, 0, 0};
  double from_start[2] = {0, 0};
  for (const Expected& x : kExpected) {
    const BroadTrial t = test::load_broad_trial(x.trial);
    const TrialRun undistorted = run(t, plain, nullptr);
    const TrialRun distorted = run(t, plain, &d);
    const TrialRun with_batch = run(t, batch_config, &d);
    const TrialRun learnt = run(t, online, &d);
    ASSERT_TRUE(learnt.online);
    const fusion::OnlineMagState& m = *learnt.online;
    const double h_error = (m.hard_iron_uT - d.hard_iron_uT).norm();
    const double s_error = 100 * test::relative_frobenius(m.soft_iron, s_true);
    std::printf("%-44s %8.3f %8.3f %8.3f %8.3f %7.1f %8.3f %7.2f  [%.2f %.2f %.2f]; %llu/%llu\n", x.trial,
                undistorted.total_rmse_deg, distorted.total_rmse_deg, with_batch.total_rmse_deg, learnt.total_rmse_deg,
                learnt.ready_after_s, h_error, s_error, m.hard_iron_uT.x(), m.hard_iron_uT.y(), m.hard_iron_uT.z(),
                static_cast<unsigned long long>(learnt.counters.pairs_used),
                static_cast<unsigned long long>(learnt.counters.pairs_gated));
    sum[0] += undistorted.total_rmse_deg;
    sum[1] += distorted.total_rmse_deg;
    sum[2] += with_batch.total_rmse_deg;
    sum[3] += learnt.total_rmse_deg;
    from_start[0] += undistorted.total_from_trial_start_deg;
    from_start[1] += learnt.total_from_trial_start_deg;
    EXPECT_LT(learnt.total_rmse_deg, 1.1 * x.online_deg + 0.1) << x.trial;
    EXPECT_TRUE(m.ready) << x.trial;
    EXPECT_LT(h_error, 1.1 * x.h_error_uT + 0.1) << x.trial;
    EXPECT_GT(distorted.total_rmse_deg, 10.0 * undistorted.total_rmse_deg) << x.trial << ": the distortion should matter";
  }
  std::printf("%-44s %8.3f %8.3f %8.3f %8.3f\n", "mean (9 trials)", sum[0] / 9, sum[1] / 9, sum[2] / 9, sum[3] / 9);
  std::printf("scored from 60 s after each trial's first sample instead: undistorted %.3f, online %.3f\n",
              from_start[0] / 9, from_start[1] / 9);
  EXPECT_LT(sum[3] / 9, 1.1 * kMeanOnline_deg);
  EXPECT_LT(sum[3] / 9, 0.05 * sum[1] / 9) << "the online estimate should undo most of the distortion";
}

}  // namespace
}  // namespace imud::calib
