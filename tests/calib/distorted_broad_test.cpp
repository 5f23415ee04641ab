// BROAD with a known hard and soft iron on its magnetometer (known_distortion.hpp: h of 20–60 µT,
// S with eigenvalues 0.8–1.25 in random axes; seeds of our own), fitted on one trial.
//
// BROAD's readings as recorded are themselves not quite on a sphere: the same fit on the undistorted
// trial finds S₀ with ‖S₀ − I‖ / ‖I‖ ≈ 1.6 % and h₀ ≈ 0.4 µT. The distorted readings' exact
// calibration is therefore the composite of the two: m = S₀ (S_t (m_d − h_t) − h₀), whose symmetric
// part (polar decomposition; the rotation part is unobservable from norms) is what a fit can give.
// The tests check h against the nominal h_t (0.5 µT) and S against the composite (1 %), print the
// nominal S error, and compare the 9D scores with the trials calibrated by the fit of the undistorted
// trial (the same calibration had the sensor had no added distortion), within 3 %.
#include "broad_trial.hpp"
#include "known_distortion.hpp"

#include "imud/calib/mag_calibration.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdio>

namespace imud::calib {
namespace {

using test::BroadTrial;
using test::KnownDistortion;

// The trial the fit runs on: slow rotations through most directions, no disturbance.
constexpr const char* kFitTrial = "02_undisturbed_slow_rotation_B";
constexpr unsigned kSeeds[] = {2201, 2202, 2203, 2204, 2205};

std::vector<Eigen::Vector3d> field_readings(const BroadTrial& t, const KnownDistortion* d) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& s : t.samples)
    if (s.mag_uT) out.push_back(d ? d->distort(*s.mag_uT) : *s.mag_uT);
  return out;
}

MagCalibration fit_or_fail(const std::vector<Eigen::Vector3d>& readings, const MagFitOptions& options) {
  const auto r = fit_mag_calibration(readings, options);
  EXPECT_TRUE(r.calibration) << r.error;
  return r.calibration.value_or(MagCalibration{});
}

fusion::SensorCalibration as_stage(const MagCalibration& c) {
  fusion::SensorCalibration s;
  s.mag_hard_iron_uT = c.hard_iron_uT;
  s.mag_soft_iron = c.soft_iron;
  return s;
}

TEST(DistortedBroad, BatchFitRecoversTheDistortion) {
  const BroadTrial trial = test::load_broad_trial(kFitTrial);
  // The fitted norm of the recorded trial is the scale the distorted fits are given.
  const MagCalibration own = fit_or_fail(field_readings(trial, nullptr), {});
  MagFitOptions options;
  options.field_uT = own.field_uT;
  const MagCalibration own_scaled = fit_or_fail(field_readings(trial, nullptr), options);
  std::printf("recorded trial: h0 %.3f uT, |S0 - I| / |I| %.3f %%, residual %.3f uT\n", own_scaled.hard_iron_uT.norm(),
              100 * test::relative_frobenius(own_scaled.soft_iron, Eigen::Matrix3d::Identity()), own_scaled.residual_rms_uT);
  for (unsigned seed : kSeeds) {
    const KnownDistortion d(seed);
    const MagCalibration c = fit_or_fail(field_readings(trial, &d), options);
    const Eigen::Matrix3d k = own_scaled.soft_iron * d.soft_iron;
    const Eigen::Matrix3d composite_s = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(k.transpose() * k).operatorSqrt();
    const Eigen::Vector3d composite_h = d.hard_iron_uT + d.soft_iron_inverse * own_scaled.hard_iron_uT;
    const double h_error = (c.hard_iron_uT - d.hard_iron_uT).norm();
    const double s_nominal = test::relative_frobenius(c.soft_iron, d.soft_iron);
    const double s_composite = test::relative_frobenius(c.soft_iron, composite_s);
    std::printf("seed %u: true |h| %.2f uT, eigenvalues of S %.3f %.3f %.3f; h error %.3f uT (composite %.4f), "
                "S error %.3f %% (composite %.4f %%), residual %.3f uT, coverage %d/26\n",
                seed, d.hard_iron_uT.norm(), Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(d.soft_iron).eigenvalues()[0],
                Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(d.soft_iron).eigenvalues()[1],
                Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(d.soft_iron).eigenvalues()[2], h_error,
                (c.hard_iron_uT - composite_h).norm(), 100 * s_nominal, 100 * s_composite, c.residual_rms_uT,
                c.coverage.cells_covered);
    EXPECT_LT(h_error, 0.5) << seed;
    EXPECT_LT(s_composite, 0.01) << seed;
    EXPECT_LT(s_nominal, 0.02) << seed;  // the recorded trial's own 1.6 %, plus the fit's error
  }
}

TEST(DistortedBroad, CalibratedNineDTotalWithinThreePercent) {
  const KnownDistortion d(kSeeds[0]);
  const BroadTrial fit_trial = test::load_broad_trial(kFitTrial);
  const MagCalibration own = fit_or_fail(field_readings(fit_trial, nullptr), {});
  MagFitOptions options;
  options.field_uT = own.field_uT;
  const MagCalibration batch = fit_or_fail(field_readings(fit_trial, &d), options);

  const auto distort = [&d](fusion::ImuSample& s) {
    if (s.mag_uT) s.mag_uT = d.distort(*s.mag_uT);
  };
  fusion::TrackerConfig plain;
  fusion::TrackerConfig recorded_calibrated;
  recorded_calibrated.calibration = as_stage(own);
  fusion::TrackerConfig calibrated;
  calibrated.calibration = as_stage(batch);
  std::printf("%-42s %11s %11s %11s %11s\n", "9D total RMSE [deg]", "undistorted", "distorted", "batch",
              "undist+fit");
  double sum[4] = {0, 0, 0, 0};
  for (const char* name : test::kBroadTrials) {
    const BroadTrial t = test::load_broad_trial(name);
    const double undistorted = test::total_rmse_deg(t, plain);
    const double distorted = test::total_rmse_deg(t, plain, distort);
    const double with_batch = test::total_rmse_deg(t, calibrated, distort);
    const double reference = test::total_rmse_deg(t, recorded_calibrated);
    std::printf("%-42s %11.3f %11.3f %11.3f %11.3f\n", name, undistorted, distorted, with_batch, reference);
    sum[0] += undistorted;
    sum[1] += distorted;
    sum[2] += with_batch;
    sum[3] += reference;
    EXPECT_LT(std::abs(with_batch - reference), 0.03 * reference) << name;
    EXPECT_GT(distorted, 10.0 * undistorted) << name << ": the distortion should matter";
  }
  std::printf("%-42s %11.3f %11.3f %11.3f %11.3f\n", "mean (9 trials)", sum[0] / 9, sum[1] / 9, sum[2] / 9,
              sum[3] / 9);
}

}  // namespace
}  // namespace imud::calib
