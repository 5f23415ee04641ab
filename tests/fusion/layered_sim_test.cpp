// The layered filter on simulated motion with known truth: the orientation is the simulator's body
// state at each sample instant, the gyro bias the IMU model's. Disturbances a real sensor meets are
// injected into the samples, where the truth says exactly what they are: a magnet next to the sensor
// (a world-fixed field added to the earth's), vibration (a kinetic acceleration added to the specific
// force). The simulator samples instantaneous rates by default, so the filter reads them as such
// here (rates_are_interval_means = false), except where the simulated IMU averages over each sample
// interval and the filter's defaults are checked against it; BROAD's recorded gyro is read as
// interval means (fusion_data).
#include "imud/fusion/metrics.hpp"
#include "imud/fusion/tracker.hpp"
#include "imud/sim/builtin_scenarios.hpp"
#include "imud/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

namespace imud::fusion {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct SimScore {
  double inclination_rms_deg = 0.0;
  double heading_rms_deg = 0.0;
  double window_heading_rms_deg = 0.0;  // inside [window_start_s, window_end_s)
  double window_disturbed_fraction = 0.0;
  Vec3 bias_error_rad_s = Vec3::Zero();  // estimate − truth at the end
  std::size_t samples = 0;
};

struct RunOptions {
  double duration_s = 60.0;
  double score_from_s = 10.0;
  double window_start_s = 0.0;
  double window_end_s = 0.0;
  bool with_mag = true;
  /// Changes a sample before the tracker sees it (time [s], body orientation truth, sample).
  std::function<void(double, const Quat&, ImuSample&)> inject;
};

TrackerConfig layered_config() {
  TrackerConfig c;
  c.filter = "layered";
  c.layered.rates_are_interval_means = false;  // the simulator samples instantaneous rates
  return c;
}

SimScore run(sim::Scenario scenario, const TrackerConfig& config, const RunOptions& o) {
  scenario.imu.with_mag = o.with_mag;
  const Vec3 true_bias_rad_s = scenario.imu.gyro.bias;  // constant: the tests switch its walk off
  sim::Simulation simulation(std::move(scenario));
  Tracker tracker(config);
  SimScore r;
  double sum_i = 0.0, sum_h = 0.0, sum_w = 0.0;
  std::size_t in_window = 0, disturbed = 0;
  const auto end_ns = static_cast<std::int64_t>(o.duration_s * 1e9);
  Vec3 last_bias_estimate = Vec3::Zero();
  while (simulation.time_ns() < end_ns) {
    auto sample = simulation.advance_to_next_imu_sample();
    if (!sample) break;
    const double t_s = static_cast<double>(sample->timestamp_ns) * 1e-9;
    const Quat q_truth = simulation.state().q_world_body;
    if (o.inject) o.inject(t_s, q_truth, *sample);
    const auto estimate = tracker.update(*sample);
    if (!estimate || sample->timestamp_ns != simulation.time_ns()) continue;
    last_bias_estimate = estimate->gyro_bias_rad_s;
    if (t_s < o.score_from_s) continue;
    const OrientationError e = orientation_error(estimate->q_world_body, q_truth);
    sum_i += e.inclination_rad * e.inclination_rad;
    sum_h += e.heading_rad * e.heading_rad;
    ++r.samples;
    if (t_s >= o.window_start_s && t_s < o.window_end_s) {
      sum_w += e.heading_rad * e.heading_rad;
      ++in_window;
      if (estimate->status & kStatusMagDisturbed) ++disturbed;
    }
  }
  const double n = static_cast<double>(r.samples);
  r.inclination_rms_deg = std::sqrt(sum_i / n) / kDeg;
  r.heading_rms_deg = std::sqrt(sum_h / n) / kDeg;
  if (in_window > 0) {
    r.window_heading_rms_deg = std::sqrt(sum_w / static_cast<double>(in_window)) / kDeg;
    r.window_disturbed_fraction = static_cast<double>(disturbed) / static_cast<double>(in_window);
  }
  r.bias_error_rad_s = last_bias_estimate - true_bias_rad_s;
  return r;
}

/// A built-in with a constant gyro bias. No bias random walk on any sensor: the gyro's truth is then
/// known at every instant, and an accelerometer bias (which tilts the measured gravity: 0.05 m/s²
/// after 300 s of BMI088 walk is 0.3°) would be an error no filter can remove.
sim::Scenario with_bias(const std::string& name, const Vec3& bias_deg_s, std::uint64_t seed = 7) {
  sim::Scenario s = sim::builtin_scenario(name);
  s.imu.gyro.bias = bias_deg_s * kDeg;
  s.imu.gyro.bias_random_walk = 0.0;
  s.imu.accel.bias_random_walk = 0.0;
  s.imu.mag.bias_random_walk = 0.0;
  s.imu.seed = seed;
  return s;
}

/// The scenario's torques start rest_s later: the body lies still (held by its spring) until then.
sim::Scenario rest_first(sim::Scenario s, double rest_s) {
  for (auto& torque : s.torques) torque.start_ns += static_cast<std::int64_t>(rest_s * 1e9);
  return s;
}

const Vec3 kBiasDegS(0.4, -0.6, 0.3);

TEST(LayeredOnSimulation, LongRestLearnsTheBiasAndHoldsStill) {
  RunOptions o;
  o.duration_s = 300.0;
  const SimScore r = run(with_bias("at-rest", kBiasDegS), layered_config(), o);
  ASSERT_GT(r.samples, 50'000u);
  // At rest the tilt is gravity's and the heading the field's; the bias comes from the rest
  // estimate (tracker) plus the filter's own Kalman filter.
  EXPECT_LT(r.inclination_rms_deg, 0.05);
  EXPECT_LT(r.heading_rms_deg, 0.3);
  // Gyro white noise 0.014 °/s/√Hz averaged over the rest estimate's 5 s: σ ≈ 0.0045 °/s.
  EXPECT_LT(r.bias_error_rad_s.cwiseAbs().maxCoeff(), 0.025 * kDeg) << r.bias_error_rad_s.transpose() / kDeg;
}

TEST(LayeredOnSimulation, TumblingBodyWithBias6D) {
  // Flips every few seconds about changing axes, 170 °/s: the rest estimate never runs, so the bias
  // is learnt in motion from the tilt correction alone.
  RunOptions o;
  o.duration_s = 120.0;
  o.with_mag = false;
  const SimScore r = run(with_bias("tumbling", kBiasDegS), layered_config(), o);
  ASSERT_GT(r.samples, 10'000u);
  EXPECT_LT(r.inclination_rms_deg, 0.4);
  // Horizontal bias components are observable from gravity as the body tumbles through all axes.
  EXPECT_LT(r.bias_error_rad_s.norm(), 0.12 * kDeg) << r.bias_error_rad_s.transpose() / kDeg;

  TrackerConfig no_motion_bias = layered_config();
  no_motion_bias.layered.motion_bias = false;
  const SimScore without = run(with_bias("tumbling", kBiasDegS), no_motion_bias, o);
  EXPECT_GT(without.inclination_rms_deg, 1.5 * r.inclination_rms_deg);
}

TEST(LayeredOnSimulation, TumblingBodyWithBias9D) {
  RunOptions o;
  o.duration_s = 120.0;
  const SimScore r = run(with_bias("tumbling", kBiasDegS), layered_config(), o);
  EXPECT_LT(r.inclination_rms_deg, 0.4);
  EXPECT_LT(r.heading_rms_deg, 0.4);
  EXPECT_LT(r.bias_error_rad_s.norm(), 0.12 * kDeg) << r.bias_error_rad_s.transpose() / kDeg;
}

TEST(LayeredOnSimulation, ASwingFromTheFirstSampleTeachesNoBias) {
  // The wobble, swinging from its first sample, with a world-fixed kinetic acceleration of
  // 1.5 and 1.0 m/s² at 0.9 Hz (a pendulum released, a wand in a hand): the tilt low-pass starts as
  // the mean of readings 9° apart, and the bias filter must not read its settling as a bias
  // (TiltStartUp, layered_filter.hpp). 6D: only the tilt teaches the bias.
  RunOptions o;
  o.duration_s = 60.0;
  o.with_mag = false;
  o.inject = [](double t_s, const Quat& q_world_body, ImuSample& s) {
    const double phase = 2.0 * std::numbers::pi * 0.9 * t_s;
    if (s.accel_m_s2) *s.accel_m_s2 += q_world_body.conjugate() * Vec3(1.5 * std::sin(phase), 1.0 * std::cos(phase), 0.0);
  };
  sim::Scenario swinging = with_bias("wobble", kBiasDegS);
  const SimScore r = run(swinging, layered_config(), o);
  std::printf("swinging from the first sample, 6D: inclination %.3f deg, bias error %.3f deg/s\n", r.inclination_rms_deg,
              r.bias_error_rad_s.head<2>().norm() / kDeg);
  // At the time of writing: inclination from 10 s 0.20°, bias off by 0.002 °/s at 60 s; with the
  // steady-state measurement model alone (no start-up variance) 0.76° and 0.036 °/s.
  EXPECT_LT(r.inclination_rms_deg, 0.4);
  EXPECT_LT(r.bias_error_rad_s.head<2>().norm(), 0.02 * kDeg) << r.bias_error_rad_s.transpose() / kDeg;
}

TEST(LayeredOnSimulation, AnAveragingImuIsReadAsIntervalMeans) {
  // The tumbling body (170 °/s) seen by an IMU whose samples are means over their 5 ms interval
  // (interval_mean_points), as a MEMS part with an averaging decimation filter reports them. The
  // filter's default reading model is exactly that: gyro samples as interval means, accelerometer
  // and magnetometer readings at the interval's middle. Each part of it matters: reading the
  // samples as instantaneous, or the accelerometer at the interval's end, costs accuracy.
  RunOptions o;
  o.duration_s = 120.0;
  sim::Scenario averaging = with_bias("tumbling", kBiasDegS);
  averaging.imu.interval_mean_points = 20;
  TrackerConfig model;  // the defaults
  model.filter = "layered";
  TrackerConfig at_end = model;
  at_end.layered.midpoint_readings = false;
  const SimScore r = run(averaging, model, o);
  const SimScore end = run(averaging, at_end, o);
  const SimScore instantaneous = run(averaging, layered_config(), o);
  ASSERT_GT(r.samples, 10'000u);
  EXPECT_LT(r.inclination_rms_deg, 0.25);
  EXPECT_LT(r.heading_rms_deg, 0.3);
  // At the time of writing: 0.15° against 0.52° (end) and 0.53° (instantaneous); heading 0.20°
  // against 0.26° and 0.27°.
  EXPECT_LT(r.inclination_rms_deg, 0.5 * end.inclination_rms_deg);
  EXPECT_LT(r.inclination_rms_deg, 0.5 * instantaneous.inclination_rms_deg);
  EXPECT_LT(r.heading_rms_deg, end.heading_rms_deg);
  EXPECT_LT(r.heading_rms_deg, instantaneous.heading_rms_deg);
}

TEST(LayeredOnSimulation, MagnetNextToTheSensorIsRiddenOutOnTheGyro) {
  // From 40 s to 55 s a magnet lies next to the wobbling sensor: a 35 µT field adds to the earth's
  // (20 µT north, 40 µT down), changing norm and dip. The filter must see it and keep the heading
  // on the gyro; without rejection it follows the magnet's false north. (The sensor only turns on
  // its pivot, so the added field is uniform, as a changed environment would be: held for more than
  // new_field_s of rotation it would become the new reference, as it should.)
  RunOptions o;
  o.duration_s = 80.0;
  o.window_start_s = 40.0;
  o.window_end_s = 55.0;
  const Vec3 magnet_world_uT(25.0, -15.0, 20.0);
  o.inject = [&](double t_s, const Quat& q_world_body, ImuSample& s) {
    if (s.mag_uT && t_s >= 40.0 && t_s < 55.0) *s.mag_uT += q_world_body.conjugate() * magnet_world_uT;
  };
  // The sensor lies still for its first 10 s (powered up on a desk), so the bias is known from
  // rest before the magnet comes: the vertical component, which only the field shows in motion,
  // is otherwise learnt over minutes.
  const SimScore r = run(rest_first(with_bias("wobble", kBiasDegS), 10.0), layered_config(), o);
  EXPECT_GT(r.window_disturbed_fraction, 0.95);
  EXPECT_LT(r.window_heading_rms_deg, 1.0) << "bias error " << r.bias_error_rad_s.transpose() / kDeg;
  EXPECT_LT(r.inclination_rms_deg, 0.5);

  TrackerConfig no_rejection = layered_config();
  no_rejection.layered.mag_rejection = false;
  const SimScore exposed = run(rest_first(with_bias("wobble", kBiasDegS), 10.0), no_rejection, o);
  EXPECT_GT(exposed.window_heading_rms_deg, 5.0 * r.window_heading_rms_deg);
}

TEST(LayeredOnSimulation, VibrationAveragesOutOfTheTilt) {
  // A motor shakes the wobbling sensor: 6 m/s² at 23 Hz horizontally and 4 m/s² at 31 Hz
  // vertically (world frame), far above the accelerometer low-pass cutoff (0.075 Hz at τ = 3 s).
  RunOptions o;
  o.duration_s = 90.0;
  o.with_mag = false;
  o.inject = [](double t_s, const Quat& q_world_body, ImuSample& s) {
    if (!s.accel_m_s2) return;
    const double w1 = 2.0 * std::numbers::pi * 23.0, w2 = 2.0 * std::numbers::pi * 31.0;
    const Vec3 shake_world(6.0 * std::sin(w1 * t_s), 6.0 * std::cos(w1 * t_s), 4.0 * std::sin(w2 * t_s));
    *s.accel_m_s2 += q_world_body.conjugate() * shake_world;
  };
  const SimScore shaken = run(with_bias("wobble", kBiasDegS), layered_config(), o);
  TrackerConfig complementary = layered_config();
  complementary.filter = "complementary";
  const SimScore shaken_complementary = run(with_bias("wobble", kBiasDegS), complementary, o);
  o.inject = nullptr;
  const SimScore calm = run(with_bias("wobble", kBiasDegS), layered_config(), o);
  // The shaking itself passes the low-pass at ~1e-5 of its amplitude; what it costs is a slower
  // in-motion bias estimate (0.16° calm, 0.36° shaken at the time of writing). The complementary
  // filter, correcting from the raw reading, tilts by 2.2° here.
  EXPECT_LT(shaken.inclination_rms_deg, 0.5);
  EXPECT_LT(shaken.inclination_rms_deg, calm.inclination_rms_deg + 0.3);
  EXPECT_LT(3.0 * shaken.inclination_rms_deg, shaken_complementary.inclination_rms_deg);
}

TEST(LayeredOnSimulation, TurntableKeepsTiltAndHeading) {
  RunOptions o;
  o.duration_s = 60.0;
  const SimScore r = run(with_bias("turntable", kBiasDegS), layered_config(), o);
  EXPECT_LT(r.inclination_rms_deg, 0.5);
  EXPECT_LT(r.heading_rms_deg, 1.0);
}

}  // namespace
}  // namespace imud::fusion

namespace imud::fusion {
namespace {

/// The built-in wobble as `imuctl sim wobble --rate R --duration 120` makes it, run through
/// `config` as `imuctl fuse` would, scored (and its disturbed rows counted) from 10 s on.
SimScore wobble_at(double rate_hz, const TrackerConfig& config) {
  sim::Scenario s = sim::builtin_scenario("wobble");
  s.imu.rate_hz = rate_hz;
  RunOptions o;
  o.duration_s = 120.0;
  o.window_start_s = 10.0;
  o.window_end_s = 120.0;
  return run(s, config, o);
}

TEST(LayeredOnSimulation, TheHeadingHoldsAtAThousandReadingsASecond) {
  // The same wobble, its magnetometer read at 100 Hz and at 1 kHz (per reading √10 times the noise:
  // the model's noise density over the wider band). The heading layer runs every 20 ms at both; on
  // one reading in twenty at 1 kHz it carried that noise into the disturbance detector, which then
  // never found the field undisturbed (heading RMSE 5.8° against 0.64° at 100 Hz). On the mean of
  // the readings since its last run, the faster rate is the better: the same noise density,
  // averaged over the same 20 ms.
  SimScore score[2];
  double disturbed_fraction[2];
  for (int i = 0; i < 2; ++i) {
    const double rate_hz = i == 0 ? 100.0 : 1000.0;
    score[i] = wobble_at(rate_hz, TrackerConfig{});
    disturbed_fraction[i] = score[i].window_disturbed_fraction;
    std::printf("%4.0f Hz: heading %.3f deg, inclination %.3f deg; field called disturbed on %.1f %% of 10-120 s\n",
                rate_hz, score[i].heading_rms_deg, score[i].inclination_rms_deg, 100 * disturbed_fraction[i]);
  }
  EXPECT_LT(disturbed_fraction[1], 0.01);
  EXPECT_LT(score[1].heading_rms_deg, 1.2 * score[0].heading_rms_deg);
  EXPECT_LT(score[1].heading_rms_deg, 1.0);
}

}  // namespace
}  // namespace imud::fusion

namespace imud::fusion {
namespace {

TEST(ComplementaryOnSimulation, TheFieldTestHoldsAtAThousandReadingsASecond) {
  // The complementary filter tests each field reading's norm and dip against its reference; read
  // one by one at 1 kHz (6 µT of noise per axis and reading) 38 % of them failed, against 4 in
  // 12,000 at 100 Hz. Tested low-passed over kMagTestLowpass_s, the same noise at both rates.
  TrackerConfig config;
  config.filter = "complementary";
  for (const double rate_hz : {100.0, 1000.0}) {
    const SimScore score = wobble_at(rate_hz, config);
    std::printf("%4.0f Hz: heading %.3f deg; field called disturbed on %.2f %% of 10-120 s\n", rate_hz,
                score.heading_rms_deg, 100 * score.window_disturbed_fraction);
    EXPECT_LT(score.window_disturbed_fraction, 0.001) << rate_hz << " Hz";
  }
}

}  // namespace
}  // namespace imud::fusion
