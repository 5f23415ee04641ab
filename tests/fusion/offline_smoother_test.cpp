// The offline smoother on simulated motion with known truth: its error must be below the forward
// (online) tracker's on every axis, roll, pitch and heading, since it sees the samples after each
// one as well. The IMU averages over each sample interval (as MEMS parts and BROAD's do), so the
// filters' default reading model applies.
#include "imud/fusion/euler.hpp"
#include "imud/fusion/offline_smoother.hpp"
#include "imud/fusion/tracker.hpp"
#include "imud/sim/builtin_scenarios.hpp"
#include "imud/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <array>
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

Recording record(const std::string& scenario_name, double duration_s, bool with_mag) {
  sim::Scenario s = sim::builtin_scenario(scenario_name);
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
  // At the time of writing: heading 0.44° against 2.20°, pitch 0.076° against 0.148°, roll 0.090°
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
}

}  // namespace
}  // namespace imud::fusion
