// The IMU model: what a sensor on the body reads, and the statistics of its errors.

#include "imud/sim/imu_model.hpp"
#include "imud/sim/scenario.hpp"
#include "imud/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace {

using imud::sim::ImuModel;
using imud::sim::ImuParams;
using imud::sim::Quat;
using imud::sim::SensorErrorParams;
using imud::sim::TrueImuSignals;
using imud::sim::Vec3;
namespace fusion = imud::fusion;

constexpr double kG0 = 9.80665;

ImuParams clean_params() {
  ImuParams p;
  p.gyro = SensorErrorParams{};
  p.accel = SensorErrorParams{};
  p.mag = SensorErrorParams{};
  return p;
}

struct Stats {
  double mean = 0.0;
  double stddev = 0.0;
};

Stats stats(const std::vector<double>& v) {
  Stats s;
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.stddev = std::sqrt(ss / static_cast<double>(v.size() - 1));
  return s;
}

TEST(ImuModel, AtRestReadsMinusGravityAndFieldInBodyFrame) {
  // Pivoted body turned +90° about x. Rᵀ = Rx(−90°) maps (x, y, z) → (x, z, −y), so
  // f_body = Rᵀ (0 − g) = Rᵀ (0, 0, 9.80665) = (0, 9.80665, 0) and
  // B_body = Rᵀ (0, 20, −40) = (0, −40, −20).
  imud::sim::Scenario sc;
  sc.pivot = true;
  sc.q_world_body = fusion::from_axis_angle(Vec3::UnitX(), std::numbers::pi / 2.0);
  sc.imu.ideal = true;
  imud::sim::Simulation sim(sc);
  for (int i = 0; i < 3; ++i) {
    const auto s = sim.advance_to_next_imu_sample();
    ASSERT_TRUE(s);
    EXPECT_NEAR((s->gyro_rad_s).norm(), 0.0, 1e-15);
    EXPECT_NEAR((*s->accel_m_s2 - Vec3(0.0, kG0, 0.0)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((*s->mag_uT - Vec3(0.0, -40.0, -20.0)).norm(), 0.0, 1e-12);
  }
}

TEST(ImuModel, LevelAtRestReadsPlusGUp) {
  imud::sim::Scenario sc;
  sc.pivot = true;
  sc.imu.ideal = true;
  imud::sim::Simulation sim(sc);
  const auto s = sim.advance_to_next_imu_sample();
  ASSERT_TRUE(s);
  EXPECT_EQ(*s->accel_m_s2, Vec3(0.0, 0.0, kG0));
}

TEST(ImuModel, FreeFallReadsZeroSpecificForce) {
  imud::sim::Scenario sc;
  sc.velocity_world_m_s = Vec3(1.0, 0.0, 3.0);
  sc.imu.ideal = true;
  imud::sim::Simulation sim(sc);
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(sim.advance_to_next_imu_sample()->accel_m_s2->norm(), 0.0, 1e-12);
}

TEST(ImuModel, WhiteNoiseMatchesDensity) {
  // σ = density · √rate = 0.01 · √400 = 0.2 rad/s. With N = 40000 the sample σ has a relative
  // standard error of 1/√(2N) = 0.35 %: 2 % is ~6 standard errors. The mean's standard error is
  // σ/√N = 1e-3.
  ImuParams p = clean_params();
  p.rate_hz = 400.0;
  p.seed = 42;
  p.gyro.noise_density = 0.01;
  ImuModel imu(p);
  std::vector<double> x, y, z;
  TrueImuSignals truth;
  truth.omega_body_rad_s = Vec3(0.5, 0.0, -0.25);
  for (int k = 0; k < 40'000; ++k) {
    const auto s = imu.measure(imu.next_sample_time_ns(), truth);
    x.push_back(s.gyro_rad_s.x() - 0.5);
    y.push_back(s.gyro_rad_s.y());
    z.push_back(s.gyro_rad_s.z() + 0.25);
  }
  for (const auto& v : {x, y, z}) {
    const Stats st = stats(v);
    EXPECT_NEAR(st.stddev, 0.2, 0.02 * 0.2);
    EXPECT_NEAR(st.mean, 0.0, 5e-3);
  }
}

TEST(ImuModel, BiasRandomWalkIncrementsMatchDensity) {
  // Δb per sample has σ = rw · √Δt = 0.01 · √0.01 = 1e-3 (no white noise, so consecutive readings
  // of a constant truth differ by exactly the bias increment).
  ImuParams p = clean_params();
  p.rate_hz = 100.0;
  p.seed = 7;
  p.accel.bias_random_walk = 0.01;
  ImuModel imu(p);
  TrueImuSignals truth;
  std::vector<double> increments;
  double previous = imu.measure(imu.next_sample_time_ns(), truth).accel_m_s2->x();
  for (int k = 0; k < 20'000; ++k) {
    const double now = imu.measure(imu.next_sample_time_ns(), truth).accel_m_s2->x();
    increments.push_back(now - previous);
    previous = now;
  }
  EXPECT_NEAR(stats(increments).stddev, 1e-3, 0.03 * 1e-3);
}

TEST(ImuModel, SaturationClampsAtRange) {
  ImuParams p = clean_params();
  p.gyro.range = Vec3::Constant(34.9);
  ImuModel imu(p);
  TrueImuSignals truth;
  truth.omega_body_rad_s = Vec3(100.0, -100.0, 1.0);
  const auto s = imu.measure(0, truth);
  EXPECT_EQ(s.gyro_rad_s, Vec3(34.9, -34.9, 1.0));
}

TEST(ImuModel, HeldSensorRepeatsItsReadingAndAveragesTheRowsItStandsFor) {
  // Gyro hold 2, accelerometer hold 3, interval means: a new reading on rows 0, 2, 4 (gyro) and 0, 3
  // (accelerometer), each the mean of the rows' truths since the previous new reading (row 0 alone).
  ImuParams p = clean_params();
  p.interval_mean_points = 4;
  p.gyro.hold = 2;
  p.accel.hold = 3;
  ImuModel imu(p);
  std::vector<fusion::ImuSample> rows;
  for (int k = 0; k < 6; ++k) {
    TrueImuSignals truth;
    truth.omega_body_rad_s = Vec3(k, 0.0, 0.0);
    truth.specific_force_body_m_s2 = Vec3(0.0, 10.0 * k, 0.0);
    rows.push_back(imu.measure(k * 10'000'000, truth));
  }
  const double gyro_x[] = {0, 0, 1.5, 1.5, 3.5, 3.5};  // (1 + 2) / 2, (3 + 4) / 2
  const double accel_y[] = {0, 0, 0, 20, 20, 20};       // (10 + 20 + 30) / 3
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(rows[k].gyro_rad_s.x(), gyro_x[k]) << k;
    EXPECT_EQ(rows[k].accel_m_s2->y(), accel_y[k]) << k;
  }
  // Instantaneous sensors take the truth of the row that makes the new reading.
  p.interval_mean_points = 0;
  ImuModel instant(p);
  for (int k = 0; k < 3; ++k) {
    TrueImuSignals truth;
    truth.omega_body_rad_s = Vec3(k, 0.0, 0.0);
    EXPECT_EQ(instant.measure(k * 10'000'000, truth).gyro_rad_s.x(), k == 1 ? 0.0 : k) << k;
  }
}

TEST(ImuModel, DuplicateRowsComeAtTheirProbability) {
  ImuParams p = clean_params();
  p.duplicate_row_probability = 0.1;
  ImuModel imu(p);
  int duplicated = 0;
  const int n = 100'000;
  for (int k = 0; k < n; ++k) duplicated += imu.duplicate_row() ? 1 : 0;
  // Binomial: σ = √(n p (1 − p)) ≈ 95.
  EXPECT_NEAR(duplicated, 0.1 * n, 5 * 95);
  p.ideal = true;
  ImuModel ideal(p);
  for (int k = 0; k < 1000; ++k) EXPECT_FALSE(ideal.duplicate_row());
}

TEST(ImuModel, QuantizationRoundsToResolution) {
  ImuParams p = clean_params();
  p.mag.resolution = 0.3;
  ImuModel imu(p);
  TrueImuSignals truth;
  truth.mag_body_uT = Vec3(0.44, 0.46, -20.0);  // → 0.3, 0.6, −20.1 (nearest multiples of 0.3: 1.47, 1.53, −66.7 LSB)
  const Vec3 m = *imu.measure(0, truth).mag_uT;
  EXPECT_NEAR(m.x(), 0.3, 1e-12);
  EXPECT_NEAR(m.y(), 0.6, 1e-12);
  EXPECT_NEAR(m.z(), -20.1, 1e-12);
}

TEST(ImuModel, ScaleFactorAndMisalignment) {
  // (1 + diag(0.01, −0.02, 0) + M) (1, 2, 3) with M01 = 0.001, M20 = 0.002:
  // x = 1.01 · 1 + 0.001 · 2 = 1.012; y = 0.98 · 2 = 1.96; z = 3 + 0.002 · 1 = 3.002; then bias.
  ImuParams p = clean_params();
  p.gyro.scale_factor = Vec3(0.01, -0.02, 0.0);
  p.gyro.misalignment(0, 1) = 0.001;
  p.gyro.misalignment(2, 0) = 0.002;
  p.gyro.bias = Vec3(0.1, 0.0, 0.0);
  ImuModel imu(p);
  TrueImuSignals truth;
  truth.omega_body_rad_s = Vec3(1.0, 2.0, 3.0);
  const Vec3 g = imu.measure(0, truth).gyro_rad_s;
  EXPECT_NEAR(g.x(), 1.112, 1e-12);
  EXPECT_NEAR(g.y(), 1.96, 1e-12);
  EXPECT_NEAR(g.z(), 3.002, 1e-12);
}

TEST(ImuModel, SameSeedSameOutputOtherSeedOtherOutput) {
  auto run = [](std::uint64_t seed) {
    ImuParams p;  // datasheet defaults, noisy
    p.seed = seed;
    ImuModel imu(p);
    std::vector<double> out;
    for (int k = 0; k < 100; ++k) out.push_back(imu.measure(imu.next_sample_time_ns(), {}).gyro_rad_s.x());
    return out;
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
}

TEST(ImuModel, IdealBypassesEverything) {
  ImuParams p;  // noisy defaults...
  p.ideal = true;
  p.timestamp_jitter_s = 1e-3;
  p.gyro.bias = Vec3(1.0, 1.0, 1.0);
  ImuModel imu(p);
  TrueImuSignals truth;
  truth.omega_body_rad_s = Vec3(0.123456789, 0.0, 0.0);
  EXPECT_EQ(imu.next_sample_time_ns(), 0);
  EXPECT_EQ(imu.next_sample_time_ns(), 5'000'000);  // 200 Hz, no jitter when ideal
  EXPECT_EQ(imu.measure(0, truth).gyro_rad_s, truth.omega_body_rad_s);
}

TEST(ImuModel, DefaultsAreTheDatasheetNumbers) {
  const ImuParams p;
  EXPECT_NEAR(p.gyro.noise_density, 0.014 * std::numbers::pi / 180.0, 1e-12);    // 0.014 °/s/√Hz
  EXPECT_NEAR(p.accel.noise_density, 175e-6 * kG0, 1e-12);                      // 175 µg/√Hz
  EXPECT_NEAR(p.gyro.range.x(), 2000.0 * std::numbers::pi / 180.0, 1e-12);      // ±2000 °/s
  EXPECT_NEAR(p.accel.range.x(), 6.0 * kG0, 1e-12);                             // ±6 g
  EXPECT_NEAR(p.mag.resolution, 0.3, 1e-15);                                    // 0.3 µT
  EXPECT_EQ(p.magnetic_field_world_uT, Vec3(0.0, 20.0, -40.0));
}

TEST(ImuModel, TimestampJitterHasTheGivenSigmaAndStaysMonotonic) {
  ImuParams p = clean_params();
  p.rate_hz = 100.0;
  p.timestamp_jitter_s = 1e-4;  // 100 µs on a 10 ms period
  ImuModel imu(p);
  std::vector<double> offsets;
  std::int64_t previous = -1;
  for (int k = 0; k < 20'000; ++k) {
    const std::int64_t t = imu.next_sample_time_ns();
    ASSERT_GT(t, previous);
    previous = t;
    offsets.push_back(static_cast<double>(t - k * 10'000'000LL));
  }
  EXPECT_NEAR(stats(offsets).stddev, 1e5, 0.03 * 1e5);
}

TEST(ImuModel, SampleRateIndependentOfStepIsInterpolated) {
  // 300 Hz on a 1 ms step: sample instants round(k · 1e9 / 300) fall between steps. Tilted body
  // (30° about x) turning at 1 rad/s about world z (isotropic inertia: ω_world stays constant), so
  // q(t) = exp(t ẑ) q0 and the accelerometer must read R(t)ᵀ (0, 0, g) at each sample instant.
  imud::sim::Scenario sc;
  sc.pivot = true;
  sc.inertia_body_kg_m2 = imud::sim::Mat3::Identity();
  sc.q_world_body = fusion::from_axis_angle(Vec3::UnitX(), std::numbers::pi / 6.0);
  sc.omega_world_rad_s = Vec3(0.0, 0.0, 1.0);
  sc.imu.rate_hz = 300.0;
  sc.imu.ideal = true;
  imud::sim::Simulation sim(sc);
  for (int k = 0; k < 600; ++k) {
    const auto s = sim.advance_to_next_imu_sample();
    ASSERT_TRUE(s);
    ASSERT_EQ(s->timestamp_ns, std::llround(k * 1e9 / 300.0));
    const double t = static_cast<double>(s->timestamp_ns) * 1e-9;
    const Quat q = fusion::exp_rotation_vector(Vec3(0.0, 0.0, t)) * sc.q_world_body;
    const Vec3 f_expected = fusion::to_matrix(q).transpose() * Vec3(0.0, 0.0, kG0);
    const Vec3 w_expected = fusion::to_matrix(q).transpose() * Vec3(0.0, 0.0, 1.0);
    EXPECT_LT((*s->accel_m_s2 - f_expected).norm(), 1e-9) << "k = " << k;
    EXPECT_LT((s->gyro_rad_s - w_expected).norm(), 1e-9) << "k = " << k;
  }
}

TEST(ImuModel, IntervalMeansAverageTheTruthOverTheSampleInterval) {
  // A level body turning at 20 rad/s about world z, 100 Hz, on the default step: the field (0, 20,
  // −40) µT turns in the body as R(φ)ᵀ B = (20 sin φ, 20 cos φ, −40), φ = ω t. With N points, sample
  // k must read the mean of that at φ = ω (t_{k−1} + j Δt / N), j = 1..N, worked out here directly;
  // and that is within N⁻¹-order of the interval's exact mean, 20 (cos φ0 − cos φ1, sin φ1 − sin φ0)
  // / (φ1 − φ0). The gyro's mean is the constant rate.
  constexpr double kRate = 20.0, kDt = 0.01;
  constexpr int kPoints = 200;
  imud::sim::Scenario sc;
  sc.pivot = true;
  sc.inertia_body_kg_m2 = imud::sim::Mat3::Identity();
  sc.omega_world_rad_s = Vec3(0.0, 0.0, kRate);
  sc.imu.rate_hz = 1.0 / kDt;
  sc.imu.ideal = true;
  sc.imu.interval_mean_points = kPoints;
  imud::sim::Simulation sim(sc);
  const auto field = [](double phi) { return Vec3(20.0 * std::sin(phi), 20.0 * std::cos(phi), -40.0); };
  const auto s0 = sim.advance_to_next_imu_sample();
  ASSERT_TRUE(s0);
  EXPECT_LT((*s0->mag_uT - field(0.0)).norm(), 1e-9);  // the first sample has no interval
  for (int k = 1; k < 50; ++k) {
    const auto s = sim.advance_to_next_imu_sample();
    ASSERT_TRUE(s);
    const double phi0 = kRate * (k - 1) * kDt, phi1 = kRate * k * kDt;
    Vec3 points_mean = Vec3::Zero();
    for (int j = 1; j <= kPoints; ++j) points_mean += field(phi0 + (phi1 - phi0) * j / kPoints) / kPoints;
    const Vec3 exact_mean(20.0 * (std::cos(phi0) - std::cos(phi1)) / (phi1 - phi0),
                          20.0 * (std::sin(phi1) - std::sin(phi0)) / (phi1 - phi0), -40.0);
    EXPECT_LT((*s->mag_uT - points_mean).norm(), 1e-6) << "k = " << k;
    EXPECT_LT((*s->mag_uT - exact_mean).norm(), 20.0 * (phi1 - phi0) / kPoints) << "k = " << k;
    EXPECT_GT((*s->mag_uT - field(phi1)).norm(), 1.0) << "k = " << k;  // not the value at the end
    EXPECT_LT((s->gyro_rad_s - Vec3(0.0, 0.0, kRate)).norm(), 1e-9) << "k = " << k;
  }
}

}  // namespace
