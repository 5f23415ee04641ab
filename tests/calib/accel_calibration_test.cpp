// The accelerometer calibration on a simulated recording: still poses joined by turns, readings
// distorted by a known offset, scale and misalignment (a_raw = M⁻¹ a + b, so (b, M) is the answer)
// with white noise. Fourteen poses (faces and corners of a cube) give b within 1 mg and M within
// 0.1 %; six (the faces) give b and the scale factors of a diagonal M; five are an error.
#include "imud/calib/accel_calibration.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <random>

namespace imud::calib {
namespace {

constexpr double kG = fusion::kStandardGravity_m_s2;
constexpr double kMilliG = kG / 1000.0;


// Each pose: the body direction that points up; 6 s still (rest is declared after about 3 s) at 200 Hz, then a 1.5 s turn at 0.8 rad/s.
std::vector<fusion::ImuSample> simulate(const std::vector<Eigen::Vector3d>& up_in_body, const Eigen::Vector3d& b,
                                        const Eigen::Matrix3d& m, double noise_m_s2, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  const Eigen::Matrix3d m_inverse = m.inverse();
  std::vector<fusion::ImuSample> out;
  std::int64_t t_ns = 0;
  const auto push = [&](const Eigen::Vector3d& accel_true, const Eigen::Vector3d& gyro) {
    fusion::ImuSample s;
    s.timestamp_ns = t_ns;
    t_ns += 5'000'000;
    s.gyro_rad_s = gyro + 0.002 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    s.accel_m_s2 = m_inverse * accel_true + b + noise_m_s2 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    out.push_back(s);
  };
  for (const auto& up : up_in_body) {
    for (int k = 0; k < 1200; ++k) push(kG * up.normalized(), Eigen::Vector3d::Zero());
    for (int k = 0; k < 300; ++k) push(kG * up.normalized() + Eigen::Vector3d(0.3, -0.2, 0.5), Eigen::Vector3d(0.8, 0.0, 0.3));
  }
  return out;
}

std::vector<Eigen::Vector3d> faces() {
  return {Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
          -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ()};
}

std::vector<Eigen::Vector3d> faces_and_corners() {
  auto v = faces();
  for (double x : {-1.0, 1.0})
    for (double y : {-1.0, 1.0})
      for (double z : {-1.0, 1.0}) v.emplace_back(x, y, z);
  return v;
}

const Eigen::Vector3d kOffset_m_s2(0.05, -0.08, 0.12);  // 5, 8 and 12 mg

TEST(AccelCalibration, FourteenPosesRecoverOffsetScaleAndMisalignment) {
  Eigen::Matrix3d m;
  m << 1.012, 0.004, -0.003,  //
      0.004, 0.991, 0.002,    //
      -0.003, 0.002, 1.006;
  const auto r = fit_accel_calibration(simulate(faces_and_corners(), kOffset_m_s2, m, 0.02, 1));
  ASSERT_TRUE(r.calibration) << r.error;
  const AccelCalibration& c = *r.calibration;
  EXPECT_EQ(c.poses.size(), 14u);
  EXPECT_TRUE(c.misalignment_fitted);
  EXPECT_LT((c.offset_m_s2 - kOffset_m_s2).cwiseAbs().maxCoeff(), kMilliG) << c.offset_m_s2.transpose();
  EXPECT_LT((c.matrix - m).cwiseAbs().maxCoeff(), 1e-3) << c.matrix;
  EXPECT_LT(c.residual_rms_m_s2, 0.2 * kMilliG);
}

TEST(AccelCalibration, SixPosesRecoverOffsetAndScaleFactors) {
  const Eigen::Matrix3d m = Eigen::Vector3d(1.02, 0.985, 1.007).asDiagonal();
  const auto r = fit_accel_calibration(simulate(faces(), kOffset_m_s2, m, 0.02, 2));
  ASSERT_TRUE(r.calibration) << r.error;
  const AccelCalibration& c = *r.calibration;
  EXPECT_EQ(c.poses.size(), 6u);
  EXPECT_FALSE(c.misalignment_fitted);
  EXPECT_LT((c.offset_m_s2 - kOffset_m_s2).cwiseAbs().maxCoeff(), kMilliG) << c.offset_m_s2.transpose();
  EXPECT_LT((c.matrix - m).cwiseAbs().maxCoeff(), 1e-3) << c.matrix;
  EXPECT_EQ(c.matrix(0, 1), 0.0);
}

TEST(AccelCalibration, FivePosesAreAnError) {
  auto five = faces();
  five.pop_back();
  const auto r = fit_accel_calibration(simulate(five, kOffset_m_s2, Eigen::Matrix3d::Identity(), 0.02, 3));
  EXPECT_FALSE(r.calibration);
  EXPECT_EQ(r.poses.size(), 5u);
  EXPECT_NE(r.error.find("found 5 distinct still poses, at least 6"), std::string::npos) << r.error;
}

TEST(AccelCalibration, RepeatedPoseIsOneDirection) {
  auto poses = faces();
  poses.push_back(Eigen::Vector3d::UnitZ());  // back to the first... the same direction again
  EXPECT_EQ(find_still_poses(simulate(poses, kOffset_m_s2, Eigen::Matrix3d::Identity(), 0.02, 4), {}).size(), 6u);
}

}  // namespace
}  // namespace imud::calib
