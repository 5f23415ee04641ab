// Streams far slower than a USB IMU (issue 16, item 4): ArduPlane's SCALED_IMU2 telemetry arrives at
// about 4 Hz, and a fixed 0.1 s gap threshold made every step a gap, so nothing was integrated and the
// tracker stayed `initializing`. Gaps are now judged against the stream's own interval. Checked on
// the guard's rules, on the simulator at 4 Hz against its truth, and on the real x-IMU3 recording
// decimated to 4 Hz against the same filter at 100 Hz.
#include "ximu3_recording.hpp"

#include "imud/fusion/estimate.hpp"
#include "imud/fusion/input_guard.hpp"
#include "imud/fusion/metrics.hpp"
#include "imud/fusion/tracker.hpp"
#include "imud/sim/builtin_scenarios.hpp"
#include "imud/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace imud::fusion {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

ImuSample level_sample(std::int64_t t_ns) {
  ImuSample s;
  s.timestamp_ns = t_ns;
  s.accel_m_s2 = Vec3(0.0, 0.0, kStandardGravity_m_s2);
  return s;
}

TEST(NominalInterval, IsTheMedianOfRecentStepsAndIgnoresOutliers) {
  NominalInterval n;
  EXPECT_FALSE(n.interval_ns().has_value());
  n.add_step(250'000'000);
  EXPECT_EQ(n.interval_ns(), 250'000'000);
  // A 4 Hz stream with ±10 ms of jitter, a lost sample now and then and a 4 s stall.
  const std::int64_t steps_ms[] = {240, 245, 500, 238, 241, 4000, 236, 249, 240, 480, 243, 239, 242, 240, 244};
  NominalInterval m;
  for (const std::int64_t s : steps_ms) m.add_step(s * 1'000'000);
  // Sorted: 236 238 239 240 240 240 241 [242] 243 244 245 249 480 500 4000.
  EXPECT_EQ(m.interval_ns(), 242'000'000);
  // The stream changes to 100 Hz: within one window the median follows.
  for (int i = 0; i < 2 * NominalInterval::kWindow; ++i) m.add_step(10'000'000);
  EXPECT_EQ(m.interval_ns(), 10'000'000);
}

TEST(InputGuard, GapThresholdIsFiveNominalIntervalsAndAtLeastAFloor) {
  TrackerCounters counters;
  // 4 Hz: five intervals are 1.25 s.
  InputGuard slow;
  std::int64_t t = 0;
  for (int k = 0; k < 20; ++k) {
    const GuardVerdict v = slow.check(level_sample(t), counters);
    EXPECT_FALSE(v.gap) << k;
    if (k > 0) {
      EXPECT_DOUBLE_EQ(v.dt_s, 0.25) << k;
    }
    t += 250'000'000;
  }
  EXPECT_EQ(slow.gap_threshold_ns(), kGapIntervals * 250'000'000LL);
  t += 1'000'000'000;  // a 1.25 s step (four samples lost) is still integrated…
  EXPECT_FALSE(slow.check(level_sample(t), counters).gap);
  t += 1'300'000'000;  // …a longer one is a gap
  EXPECT_TRUE(slow.check(level_sample(t), counters).gap);
  EXPECT_EQ(counters.gaps, 1u);

  // 1 kHz: five intervals are 5 ms, but a stall shorter than kMinGap_s is integrated.
  InputGuard fast;
  t = 0;
  for (int k = 0; k < 20; ++k, t += 1'000'000) fast.check(level_sample(t), counters);
  EXPECT_EQ(fast.gap_threshold_ns(), static_cast<std::int64_t>(kMinGap_s * 1e9));
  // A 60 ms stall: integrated as a long step (rows lost), whose readings stand for one interval.
  const GuardVerdict stall = fast.check(level_sample(t + 60'000'000), counters);
  EXPECT_FALSE(stall.gap);
  EXPECT_TRUE(stall.long_step);
  EXPECT_DOUBLE_EQ(stall.dt_s, 0.061);
  EXPECT_DOUBLE_EQ(stall.reading_dt_s, 0.001);
  EXPECT_EQ(counters.long_steps, 1u);
  // The next row one interval later is an ordinary step again; 300 ms later, a gap.
  const GuardVerdict next = fast.check(level_sample(t + 61'000'000), counters);
  EXPECT_FALSE(next.long_step);
  EXPECT_DOUBLE_EQ(next.reading_dt_s, 0.001);
  EXPECT_TRUE(fast.check(level_sample(t + 61'000'000 + 300'000'000), counters).gap);
}

TEST(InputGuard, ConfiguredGapThresholdOverridesAndIsRangeChecked) {
  TrackerCounters counters;
  InputGuardParams p;
  p.gap_threshold_s = 0.1;  // a user's fixed threshold: a 4 Hz stream is then all gaps
  InputGuard fixed(p);
  fixed.check(level_sample(0), counters);
  EXPECT_TRUE(fixed.check(level_sample(250'000'000), counters).gap);

  // The largest allowed threshold (an hour) works: a 10 s step is integrated. 1e10 s (issue 23:
  // its nanoseconds overflowed int64 into "every sample is a gap") is refused with its range.
  p.gap_threshold_s = kMaxGapThreshold_s;
  InputGuard hour(p);
  hour.check(level_sample(0), counters);
  const GuardVerdict v = hour.check(level_sample(10'000'000'000), counters);
  EXPECT_FALSE(v.gap);
  EXPECT_DOUBLE_EQ(v.dt_s, 10.0);
  for (const double bad : {1e10, 3600.5, 0.0, -1.0, std::nan("")}) {
    TrackerConfig config;
    config.gap_threshold_s = bad;
    EXPECT_THROW(Tracker{config}, std::invalid_argument) << bad;
    TrackerConfig set;
    const auto error = set_gap_threshold(set, bad);
    ASSERT_TRUE(error.has_value()) << bad;
    EXPECT_NE(error->find("(0, 3600] s"), std::string::npos) << *error;
    EXPECT_FALSE(set.gap_threshold_s.has_value());
  }
  TrackerConfig ok;
  EXPECT_FALSE(set_gap_threshold(ok, 1e3).has_value());
  EXPECT_EQ(ok.gap_threshold_s, 1e3);
}

TEST(InputGuard, StepsBetweenExtremeTimestampsSaturateInsteadOfOverflowing) {
  TrackerCounters counters;
  InputGuard g;
  g.check(level_sample(std::numeric_limits<std::int64_t>::min()), counters);
  const GuardVerdict v = g.check(level_sample(std::numeric_limits<std::int64_t>::max()), counters);
  EXPECT_TRUE(v.accepted);
  EXPECT_TRUE(v.gap);  // a step of "forever", not a negative one
  EXPECT_EQ(v.dt_s, 0.0);
}

struct LowRateRun {
  double rms_inclination_deg = 0.0;
  std::size_t compared = 0;
  std::uint64_t gaps = 0;
  bool initializing_at_end = true;
};

/// The simulator's wobble (±20° of roll and pitch at 0.4–1.1 Hz) with its IMU at `rate_hz`, through
/// the default tracker; inclination against the simulated truth after the first 10 s.
LowRateRun wobble_at(double rate_hz, int interval_mean_points, const TrackerConfig& config) {
  sim::Scenario scenario = sim::builtin_scenario("wobble");
  scenario.imu.rate_hz = rate_hz;
  scenario.imu.interval_mean_points = interval_mean_points;
  sim::Simulation simulation(scenario);
  Tracker tracker(config);
  LowRateRun r;
  double sum2 = 0.0;
  while (simulation.time_ns() < 120'000'000'000) {
    const auto sample = simulation.advance_to_next_imu_sample();
    if (!sample) break;
    const auto e = tracker.update(*sample);
    if (!e) continue;
    r.initializing_at_end = (e->status & kStatusInitializing) != 0;
    if (sample->timestamp_ns < 10'000'000'000 || sample->timestamp_ns != simulation.time_ns()) continue;
    const double incl = orientation_error(e->q_world_body, simulation.state().q_world_body).inclination_rad;
    sum2 += incl * incl;
    ++r.compared;
  }
  r.gaps = tracker.counters().gaps;
  r.rms_inclination_deg = std::sqrt(sum2 / static_cast<double>(r.compared)) * kDegPerRad;
  return r;
}

/// The tracker configured for how the gyro's readings are made: the layered filter reads them as
/// interval means by default (rates_are_interval_means) or as instantaneous rates; the
/// complementary filter's integrator reads them as instantaneous rates at both ends of the step
/// (coning, the default) or as one constant rate over it (exponential: exact for an interval mean).
/// At 100 Hz the difference is small; at 4 Hz, where a step is a quarter of the motion's period,
/// the wrong model costs several degrees, so each run uses the one that matches its readings.
TrackerConfig config_for(const std::string& filter, bool interval_means) {
  TrackerConfig config;
  config.filter = filter;
  config.layered.rates_are_interval_means = interval_means;
  config.integrator = filter == "complementary" && interval_means ? IntegratorKind::exponential : IntegratorKind::coning;
  return config;
}

TEST(LowRateStream, SimulatedFourHertzImuTracksRollAndPitch) {
  // 4 Hz, as ArduPlane's SCALED_IMU2 telemetry; readings as snapshots (0) and as means over the
  // interval (what a decimating sensor sends).
  for (const std::string filter : {"layered", "complementary"}) {
    for (const int mean_points : {0, 250}) {
      const LowRateRun r = wobble_at(4.0, mean_points, config_for(filter, mean_points > 0));
      std::printf("%s, wobble at 4 Hz (%s readings): inclination RMS %.2f deg over %zu samples, %llu gaps\n",
                  filter.c_str(), mean_points ? "interval-mean" : "snapshot", r.rms_inclination_deg, r.compared,
                  static_cast<unsigned long long>(r.gaps));
      EXPECT_EQ(r.gaps, 0u) << filter;
      EXPECT_FALSE(r.initializing_at_end) << filter;
      ASSERT_GT(r.compared, 400u);
      EXPECT_LT(r.rms_inclination_deg, 3.0) << filter << " " << mean_points;
    }
  }
}

/// The x-IMU3 recording as a 4 Hz device would send it: each 25 samples become one, with the mean
/// gyro and accelerometer of the block (rates as interval means) and the block's last field.
std::vector<ImuSample> ximu3_at_4_hz() {
  const auto full = testing::load_ximu3(1);
  std::vector<ImuSample> out;
  for (std::size_t i = 0; i + 25 <= full.size(); i += 25) {
    ImuSample s = full[i + 24];
    Vec3 gyro = Vec3::Zero(), accel = Vec3::Zero();
    for (std::size_t j = i; j < i + 25; ++j) {
      gyro += full[j].gyro_rad_s;
      accel += *full[j].accel_m_s2;
    }
    s.gyro_rad_s = gyro / 25.0;
    s.accel_m_s2 = accel / 25.0;
    out.push_back(s);
  }
  return out;
}

TEST(LowRateStream, RealXimu3DecimatedToFourHertzTracksRollAndPitch) {
  // The same filter on the full 100 Hz recording is the reference (the recording has no truth);
  // before 100 s (a magnet comes near the still device after that).
  const auto slow = ximu3_at_4_hz();
  for (const std::string filter : {"layered", "complementary"}) {
    const TrackerConfig config = config_for(filter, true);
    Tracker reference(config);
    std::vector<Estimate> reference_at;  // by timestamp, for the slow samples' times
    std::size_t next_slow = 0;
    for (const ImuSample& s : testing::load_ximu3(1)) {
      const auto e = reference.update(s);
      if (next_slow < slow.size() && s.timestamp_ns == slow[next_slow].timestamp_ns) {
        ASSERT_TRUE(e.has_value());
        reference_at.push_back(*e);
        ++next_slow;
      }
    }
    ASSERT_EQ(reference_at.size(), slow.size());
    Tracker tracker(config);
    double sum2 = 0.0;
    std::size_t compared = 0;
    std::uint32_t last_status = kStatusInitializing;
    for (std::size_t i = 0; i < slow.size(); ++i) {
      const auto e = tracker.update(slow[i]);
      ASSERT_TRUE(e.has_value());
      last_status = e->status;
      const double t_s = static_cast<double>(slow[i].timestamp_ns) * 1e-9;
      if (t_s < 5.0 || t_s > 100.0) continue;
      const double incl = orientation_error(e->q_world_body, reference_at[i].q_world_body).inclination_rad;
      sum2 += incl * incl;
      ++compared;
    }
    const double rms_deg = std::sqrt(sum2 / static_cast<double>(compared)) * kDegPerRad;
    std::printf("%s, x-IMU3 at 4 Hz: roll/pitch (inclination) RMS against 100 Hz %.2f deg over %zu samples, "
                "%llu gaps\n",
                filter.c_str(), rms_deg, compared, static_cast<unsigned long long>(tracker.counters().gaps));
    EXPECT_EQ(tracker.counters().gaps, 0u) << filter;
    EXPECT_FALSE(last_status & kStatusInitializing) << filter;
    EXPECT_LT(rms_deg, 3.0) << filter;
  }
}

}  // namespace
}  // namespace imud::fusion
