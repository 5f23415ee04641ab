// The offline smoother on simulated motion with known truth: its error must be below the forward
// (online) tracker's on every axis, roll, pitch and heading, since it sees the samples after each
// one as well. The IMU averages over each sample interval (as MEMS parts and BROAD's do), so the
// filters' default reading model applies.
#include "imud/fusion/euler.hpp"
#include "imud/fusion/field_lag.hpp"
#include "imud/fusion/offline_smoother.hpp"
#include "imud/fusion/tracker.hpp"
#include "imud/sim/builtin_scenarios.hpp"
#include "imud/sim/scenario.hpp"
#include "imud/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <numbers>
#include <vector>

namespace imud::fusion {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Recording {
  std::vector<ImuSample> samples;
  std::vector<Quat> truth;  // q_world_body at each sample
};

Recording record(sim::Scenario s, double duration_s, bool with_mag);

Recording record(const std::string& scenario_name, double duration_s, bool with_mag) {
  return record(sim::builtin_scenario(scenario_name), duration_s, with_mag);
}

Recording record(sim::Scenario s, double duration_s, bool with_mag) {
  s.imu.gyro.bias = Vec3(0.4, -0.6, 0.3) * kDeg;
  s.imu.gyro.bias_random_walk = 0.0;
  s.imu.accel.bias_random_walk = 0.0;
  s.imu.mag.bias_random_walk = 0.0;
  s.imu.interval_mean_points = 20;
  s.imu.with_mag = with_mag;
  sim::Simulation simulation(std::move(s));
  Recording r;
  const auto end_ns = static_cast<std::int64_t>(duration_s * 1e9);
  while (simulation.time_ns() < end_ns) {
    auto sample = simulation.advance_to_next_imu_sample();
    if (!sample) break;
    if (sample->timestamp_ns != simulation.time_ns()) continue;
    r.samples.push_back(*sample);
    r.truth.push_back(simulation.state().q_world_body);
  }
  return r;
}

/// RMS error of yaw, pitch and roll (intrinsic ZYX) [deg] over the samples from score_from_s on.
std::array<double, 3> euler_rms_deg(const Recording& r, const std::vector<Estimate>& estimates,
                                    double score_from_s) {
  const EulerSequence zyx = *parse_euler_sequence("ZYX");
  std::array<double, 3> sum{};
  std::size_t n = 0;
  EXPECT_EQ(estimates.size(), r.samples.size());
  const std::int64_t from_ns = r.samples.front().timestamp_ns + static_cast<std::int64_t>(score_from_s * 1e9);
  for (std::size_t k = 0; k < estimates.size() && k < r.samples.size(); ++k) {
    EXPECT_EQ(estimates[k].timestamp_ns, r.samples[k].timestamp_ns);
    if (r.samples[k].timestamp_ns < from_ns) continue;
    const auto est = euler_from_quat(zyx, estimates[k].q_world_body).angles_rad;
    const auto truth = euler_from_quat(zyx, r.truth[k]).angles_rad;
    for (int a = 0; a < 3; ++a) {
      const double d = std::remainder(est[a] - truth[a], 2.0 * std::numbers::pi);
      sum[a] += d * d;
    }
    ++n;
  }
  for (double& s : sum) s = std::sqrt(s / static_cast<double>(n)) / kDeg;
  return sum;
}

std::vector<Estimate> online(const Recording& r, const TrackerConfig& config) {
  Tracker tracker(config);
  std::vector<Estimate> out;
  for (const ImuSample& s : r.samples)
    if (auto e = tracker.update(s)) out.push_back(*e);
  return out;
}

TEST(OfflineSmoother, BelowTheForwardFilterOnEveryAxis) {
  // The wobbling body (pitch and roll swings with turns about the vertical), 9D, with a gyro bias
  // the filters must learn. Scored from 10 s on, past the online filter's start-up, which would
  // otherwise flatter the smoother.
  const Recording r = record("wobble", 120.0, true);
  ASSERT_GT(r.samples.size(), 10'000u);
  OfflineParams params;
  params.tracker.filter = "layered";
  const auto forward = euler_rms_deg(r, online(r, params.tracker), 10.0);
  const auto smoothed = euler_rms_deg(r, smooth_offline(r.samples, params), 10.0);
  // At the time of writing: heading 0.35° against 2.20°, pitch 0.075° against 0.148°, roll 0.092°
  // against 0.160°.
  const char* names[3] = {"heading", "pitch", "roll"};
  for (int a = 0; a < 3; ++a)
    EXPECT_LT(smoothed[a], forward[a]) << names[a] << ": smoothed " << smoothed[a] << "°, forward " << forward[a] << "°";
}

TEST(OfflineSmoother, BelowTheForwardFilterIn6DTumbling) {
  // No field: the heading is the gyro's alone, carried from the forward pass's start through the
  // backward pass (one heading frame for both). Tumbling through all axes at 170 °/s.
  const Recording r = record("tumbling", 120.0, false);
  OfflineParams params;
  const auto forward = euler_rms_deg(r, online(r, params.tracker), 10.0);
  const auto smoothed = euler_rms_deg(r, smooth_offline(r.samples, params), 10.0);
  // At the time of writing: pitch 0.154° against 0.249°, roll 0.55° against 1.25°.
  EXPECT_LT(smoothed[1], forward[1]) << "pitch";
  EXPECT_LT(smoothed[2], forward[2]) << "roll";
}

/// The recording with each field reading arriving `rows` rows late (a magnetometer whose filter
/// or read-out delays it behind the gyro): row k carries the reading of row k − rows, the first
/// rows none. The truth is unchanged.
Recording with_late_field(Recording r, int rows) {
  for (std::size_t k = r.samples.size(); k-- > 0;)
    r.samples[k].mag_uT = k >= static_cast<std::size_t>(rows) ? r.samples[k - rows].mag_uT : std::nullopt;
  return r;
}

std::vector<std::uint32_t> all_rows(const Recording& r) {
  std::vector<std::uint32_t> rows(r.samples.size());
  for (std::size_t k = 0; k < rows.size(); ++k) rows[k] = static_cast<std::uint32_t>(k);
  return rows;
}

/// A hand turning a sensor one way about the vertical (45 °/s) while shaking it about the
/// horizontal axes (±2 rad/s at 2 and 3.1 Hz, ±9°): a net turn, which makes a late field a heading
/// error with a mean, and angular accelerations of 25–40 rad/s², which make its lag measurable.
sim::Scenario turning_and_shaking() {
  return sim::parse_scenario(R"(
[body]
mass = 0.1
inertia = [1e-3, 1e-3, 1e-3]
angular_velocity = [0.0, 0.0, 0.7853981633974483]
pivot = true
[[torque]]
vector = [0.025, 0.0, 0.0]
frequency = 2.0
[[torque]]
vector = [0.0, 0.039, 0.0]
frequency = 3.1
phase = 60.0
[run]
duration = "forever"
)", "turning-and-shaking");
}

TEST(FieldLag, FindsTheLagOfALateMagnetometer) {
  // The simulator's magnetometer reads at the gyro's rows; delayed by a known number of rows (and
  // none, and early), the measure finds that number: it is the shift at which the field turns as
  // the gyro says, −(∫ω dt) × m.
  const Recording r = record(turning_and_shaking(), 120.0, true);
  for (const int rows : {0, 4, 9}) {
    const Recording late = with_late_field(r, rows);
    EXPECT_NEAR(estimate_field_lag_rows(late.samples, all_rows(late), 0.05), rows, 0.25) << rows << " rows late";
  }
  // One row (5 ms, a turn of 0.2° at 45 °/s) is near the noise here (its residual is below lag 0's
  // by about one standard error): found, or left at 0, never more.
  const Recording one_late = with_late_field(r, 1);
  EXPECT_NEAR(estimate_field_lag_rows(one_late.samples, all_rows(one_late), 0.05), 0.5, 0.75);
  // Early (negative lag): row k carries row k + 3's reading.
  Recording early = r;
  for (std::size_t k = 0; k + 3 < early.samples.size(); ++k) early.samples[k].mag_uT = r.samples[k + 3].mag_uT;
  EXPECT_NEAR(estimate_field_lag_rows(early.samples, all_rows(early), 0.05), -3.0, 0.25);
  // Out of the searched range: the nearest end of it, never beyond.
  const Recording very_late = with_late_field(r, 30);
  EXPECT_LE(std::abs(estimate_field_lag_rows(very_late.samples, all_rows(very_late), 0.05)), 10);
  // A reading that is not finite is left out, not spread over the sums.
  Recording broken = with_late_field(r, 4);
  broken.samples[1000].mag_uT->x() = std::nan("");
  broken.samples[2000].gyro_rad_s.y() = 1e308;
  EXPECT_NEAR(estimate_field_lag_rows(broken.samples, all_rows(broken), 0.05), 4.0, 0.25);
  // Nothing to measure.
  Recording no_field = r;
  for (ImuSample& s : no_field.samples) s.mag_uT.reset();
  EXPECT_EQ(estimate_field_lag_rows(no_field.samples, all_rows(no_field), 0.05), 0.0);
}

TEST(OfflineSmoother, LateMagnetometerMovedToItsRows) {
  // A magnetometer 15 ms behind the gyro (3 rows at 200 Hz; BROAD's is about 11 ms, field_lag.hpp)
  // while the body turns at 45 °/s about the vertical: read at the wrong time, the field is turned
  // by ω·lag = 0.68° and pulls both passes' heading the same way, which the combination cannot
  // take out. With the readings moved back to their rows, the smoothed heading is about as good as
  // with a magnetometer on time.
  const Recording r = record(turning_and_shaking(), 120.0, true);
  const Recording late = with_late_field(r, 3);
  OfflineParams params;
  const auto on_time = euler_rms_deg(r, smooth_offline(r.samples, params), 10.0);
  const auto moved = euler_rms_deg(late, smooth_offline(late.samples, params), 10.0);
  OfflineParams unmoved_params;
  unmoved_params.max_field_lag_s = 0.0;
  const auto unmoved = euler_rms_deg(late, smooth_offline(late.samples, unmoved_params), 10.0);
  const auto forward = euler_rms_deg(late, online(late, params.tracker), 10.0);
  std::printf("late field (measured %.2f rows), heading RMS: on time %.3f°, moved %.3f°, not moved %.3f°, forward %.3f°\n",
              estimate_field_lag_rows(late.samples, all_rows(late), params.max_field_lag_s), on_time[0], moved[0], unmoved[0],
              forward[0]);
  EXPECT_LT(moved[0], forward[0]);
  // Within a tenth of a degree of on time (at the time of writing 0.254° against 0.199°: the lag
  // is measured as 3.08 rows, and the readings are interpolated between rows).
  EXPECT_LT(moved[0], on_time[0] + 0.1);
  // Not moved, the heading is off by about ω·lag: what this step is for.
  EXPECT_GT(unmoved[0], moved[0] + 0.4);
}

/// The recording with a magnet brought to the sensor and taken away again: a field fixed in the
/// body, `peak_uT` along body x at its closest, ramped in linearly over `ramp_s` from `from_s`, held,
/// and ramped out over `ramp_s` until `to_s`. The truth is unchanged.
Recording with_attached_magnet(Recording r, double from_s, double to_s, double ramp_s, double peak_uT) {
  const std::int64_t t0 = r.samples.front().timestamp_ns;
  for (ImuSample& s : r.samples) {
    if (!s.mag_uT) continue;
    const double t = 1e-9 * static_cast<double>(s.timestamp_ns - t0);
    const double in = std::clamp((t - from_s) / ramp_s, 0.0, 1.0);
    const double out = std::clamp((to_s - t) / ramp_s, 0.0, 1.0);
    s.mag_uT->x() += peak_uT * std::min(in, out);
  }
  return r;
}

TEST(OfflineSmoother, MagnetBroughtAndTakenAwayIsADisturbanceForBothPasses) {
  // A magnet approaches over 3 s, stays 30 s, leaves over 3 s, while the body turns and shakes.
  // Each pass's detector trips only once the field has left its tolerance (10 % of the norm, 10°
  // of dip), so the first readings on its way in correct that pass's heading toward the magnet's
  // field; the other pass, coming out of the disturbance there, still holds the field off and
  // calls them disturbed. Both passes must leave out what either called disturbed: then the
  // smoothed heading stays close to its value without the magnet.
  const Recording clean = record(turning_and_shaking(), 120.0, true);
  const Recording magnet = with_attached_magnet(clean, 40.0, 76.0, 3.0, 25.0);
  OfflineParams params;
  const auto without = euler_rms_deg(clean, smooth_offline(clean.samples, params), 10.0);
  const auto with = euler_rms_deg(magnet, smooth_offline(magnet.samples, params), 10.0);
  const auto forward = euler_rms_deg(magnet, online(magnet, params.tracker), 10.0);
  std::printf("magnet, heading RMS: smoothed %.3f° (without the magnet %.3f°), forward %.3f°\n", with[0], without[0],
              forward[0]);
  // At the time of writing 0.362° against 0.169° without the magnet and 0.563° forward. The rest
  // is the ramp in: each detector trips once the field is 10 % off, and the readings before bend
  // its pass's heading. (With the heading layer reading one field sample per 20 ms, as it did
  // before it averaged them, the numbers were 0.203° / 0.199° / 0.427°, and 0.360° / 0.170° /
  // 0.553° with it reading every sample: the noisier input had tripped the detectors earlier on the
  // ramp, by chance.) With each pass keeping the readings only the other called disturbed, 0.480°
  // against 0.257° then.
  EXPECT_LT(with[0], forward[0] - 0.1);
  EXPECT_LT(with[0], without[0] + 0.25);
}

TEST(OfflineSmoother, EmptyAndDroppedSamples) {
  OfflineParams params;
  EXPECT_TRUE(smooth_offline(std::vector<ImuSample>{}, params).empty());
  // A duplicate timestamp and a NaN gyro are dropped as online, and counted.
  Recording r = record("wobble", 2.0, true);
  const std::size_t n = r.samples.size();
  r.samples.insert(r.samples.begin() + 10, r.samples[9]);
  r.samples[20].gyro_rad_s.x() = std::nan("");
  TrackerCounters counters;
  const auto out = smooth_offline(r.samples, params, &counters);
  EXPECT_EQ(out.size(), n - 1);
  EXPECT_EQ(counters.dropped(), 2u);
  for (const Estimate& e : out) EXPECT_TRUE(e.q_world_body.coeffs().allFinite());
  params.initial_variance = 0.5;
  EXPECT_THROW(smooth_offline(r.samples, params), std::invalid_argument);
  params.initial_variance = 100.0;
  params.max_field_lag_s = -0.01;
  EXPECT_THROW(smooth_offline(r.samples, params), std::invalid_argument);
  params.max_field_lag_s = kMaxFieldLag_s + 0.1;
  EXPECT_THROW(smooth_offline(r.samples, params), std::invalid_argument);
}

}  // namespace
}  // namespace imud::fusion
