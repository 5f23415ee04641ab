// The batch magnetometer calibration on readings distorted by a known hard and soft iron: a field of
// 48 µT turned through every direction, with noise, gives back h and S; with a field norm given the
// scale is that norm, without it det S = 1; too few directions is an error that names them; a
// passing disturbance is dropped.
#include "imud/calib/mag_calibration.hpp"

#include "known_distortion.hpp"

#include <gtest/gtest.h>

#include <random>

namespace imud::calib {
namespace {

using test::KnownDistortion;
using test::relative_frobenius;

std::vector<Eigen::Vector3d> turned_field(const KnownDistortion& d, int n, unsigned seed, double noise_uT,
                                          bool upper_half_only = false) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < n; ++k) {
    Eigen::Vector3d u = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    if (upper_half_only) u.z() = std::abs(u.z());
    const Eigen::Vector3d noise(normal(rng), normal(rng), normal(rng));
    out.push_back(d.distort(48.0 * u) + noise_uT * noise);
  }
  return out;
}

TEST(MagCalibration, RecoversKnownHardAndSoftIron) {
  for (unsigned seed : {11u, 12u, 13u, 14u}) {
    const KnownDistortion d(seed);
    MagFitOptions o;
    o.field_uT = 48.0;
    const auto r = fit_mag_calibration(turned_field(d, 20000, seed, 0.3), o);
    ASSERT_TRUE(r.calibration) << r.error;
    EXPECT_LT((r.calibration->hard_iron_uT - d.hard_iron_uT).norm(), 0.05) << seed;
    EXPECT_LT(relative_frobenius(r.calibration->soft_iron, d.soft_iron), 1e-3) << seed;
    EXPECT_NEAR(r.calibration->residual_rms_uT, 0.3, 0.05) << seed;  // the noise along the radius
    EXPECT_EQ(r.calibration->coverage.cells_covered, 26);
    EXPECT_DOUBLE_EQ(r.calibration->field_uT, 48.0);
  }
}

TEST(MagCalibration, WithoutAFieldNormKeepsTheReadingsScale) {
  const KnownDistortion d(21);
  const auto r = fit_mag_calibration(turned_field(d, 5000, 21, 0.0));
  ASSERT_TRUE(r.calibration) << r.error;
  EXPECT_NEAR(r.calibration->soft_iron.determinant(), 1.0, 1e-9);
  // S is then the true S scaled to det 1, and F the true field over that same factor.
  const double k = std::cbrt(d.soft_iron.determinant());
  EXPECT_LT(relative_frobenius(r.calibration->soft_iron, d.soft_iron / k), 1e-9);
  EXPECT_NEAR(r.calibration->field_uT, 48.0 / k, 1e-7);
  EXPECT_LT(r.calibration->residual_rms_uT, 1e-8);
}

TEST(MagCalibration, HalfASphereIsAnErrorThatNamesTheMissingSide) {
  // The sensor saw only the upper half of the field's directions: after calibration the directions
  // are the field's own, so the missing half is exactly the −z side.
  const KnownDistortion d(31);
  const auto r = fit_mag_calibration(turned_field(d, 5000, 31, 0.05, true), {48.0, 0.75, 4.0});
  EXPECT_FALSE(r.calibration);
  EXPECT_NE(r.error.find("-z"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("directions"), std::string::npos) << r.error;
  EXPECT_LT(r.coverage.fraction(), 0.75);
}

TEST(MagCalibration, APassingDisturbanceIsDropped) {
  const KnownDistortion d(41);
  auto readings = turned_field(d, 20000, 41, 0.3);
  for (std::size_t k = 5000; k < 5400; ++k) readings[k] += Eigen::Vector3d(25.0, -10.0, 5.0);  // a magnet nearby
  const auto r = fit_mag_calibration(readings, {48.0, 0.5, 4.0});
  ASSERT_TRUE(r.calibration) << r.error;
  EXPECT_GE(r.calibration->readings_dropped, 300u);
  EXPECT_LT((r.calibration->hard_iron_uT - d.hard_iron_uT).norm(), 0.1);
  EXPECT_LT(relative_frobenius(r.calibration->soft_iron, d.soft_iron), 3e-3);
}

}  // namespace
}  // namespace imud::calib
