#include "imud/fusion/gyro_bias.hpp"
#include "imud/fusion/rest_detector.hpp"

#include <gtest/gtest.h>

#include <random>

namespace imud::fusion {
namespace {

struct Noise {
  std::mt19937_64 rng{7};
  std::normal_distribution<double> n{0.0, 1.0};
  Vec3 operator()(double sigma) { return sigma * Vec3(n(rng), n(rng), n(rng)); }
};

TEST(RestDetector, DeclaresRestAfterMinDurationOfQuietSamples) {
  RestDetector detector;  // defaults: 2°/s, 0.5 m/s², 1.5 s
  Noise noise;
  const Vec3 bias(0.01, -0.02, 0.005);
  const double dt = 0.01;
  double first_rest_s = -1.0;
  for (int k = 0; k < 300; ++k) {
    const Vec3 accel = Vec3(0, 0, 9.81) + noise(0.02);
    const bool rest = detector.update(bias + noise(0.002), &accel, k == 0 ? 0.0 : dt);
    if (rest && first_rest_s < 0) first_rest_s = k * dt;
  }
  EXPECT_NEAR(first_rest_s, 1.5, 0.011);
  EXPECT_TRUE(detector.at_rest());
}

TEST(RestDetector, MotionEndsRestAtOnce) {
  RestDetector detector;
  const Vec3 accel(0, 0, 9.81);
  for (int k = 0; k < 200; ++k) detector.update(Vec3::Zero(), &accel, k == 0 ? 0.0 : 0.01);
  ASSERT_TRUE(detector.at_rest());
  EXPECT_FALSE(detector.update(Vec3(0.5, 0, 0), &accel, 0.01));
  const Vec3 shaken(3.0, 0, 9.81);
  for (int k = 0; k < 50; ++k) detector.update(Vec3::Zero(), &accel, 0.01);
  EXPECT_FALSE(detector.update(Vec3::Zero(), &shaken, 0.01));
}

TEST(RestDetector, SteadyTurnAboutVerticalIsNotRest) {
  // Gyro and accelerometer are both perfectly steady, but 0.5 rad/s is no bias.
  RestDetector detector;
  const Vec3 accel(0, 0, 9.81);
  for (int k = 0; k < 500; ++k) EXPECT_FALSE(detector.update(Vec3(0, 0, 0.5), &accel, 0.01));
}

TEST(RestDetector, WorksWithoutAccelerometerAndResets) {
  RestDetector detector;
  for (int k = 0; k < 200; ++k) detector.update(Vec3::Zero(), nullptr, 0.01);
  EXPECT_TRUE(detector.at_rest());
  detector.reset();
  EXPECT_FALSE(detector.at_rest());
  EXPECT_FALSE(detector.update(Vec3::Zero(), nullptr, 0.01));
}

TEST(GyroBiasEstimator, MeanOfRestSamplesThenExponentialTracking) {
  GyroBiasEstimator bias;  // tau 5 s
  EXPECT_FALSE(bias.has_rest_estimate());
  bias.update_at_rest(Vec3(1, 2, 3), 0.01);
  bias.update_at_rest(Vec3(3, 4, 5), 0.01);
  EXPECT_TRUE(bias.bias_rad_s().isApprox(Vec3(2, 3, 4)));  // plain mean so far
  // After many samples a step in the bias is followed with time constant 5 s.
  GyroBiasEstimator b2;
  for (int k = 0; k < 1000; ++k) b2.update_at_rest(Vec3::Zero(), 0.01);
  for (int k = 0; k < 500; ++k) b2.update_at_rest(Vec3(1, 0, 0), 0.01);  // 5 s
  EXPECT_NEAR(b2.bias_rad_s().x(), 1.0 - std::exp(-1.0), 0.01);
}

}  // namespace
}  // namespace imud::fusion
