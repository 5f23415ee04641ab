// `imuctl calibrate mag` as a user runs it: a recording of a field turned through every direction,
// distorted by a known hard and soft iron, gives back h and S in a [device.calibration] block that
// the configuration file accepts as it is; a recording that saw half the sphere fails and names the
// missing side.
#include "imud_process.hpp"

#include "config.hpp"
#include "imud/formats/euroc_csv.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

namespace imud::e2e {
namespace {

// m_raw = S⁻¹ m + h, so (h, S) is the calibration to find; S symmetric with eigenvalues 0.85–1.2.
const Eigen::Vector3d kHardIron_uT(31.5, -22.0, 40.25);
Eigen::Matrix3d soft_iron() {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  return r * Eigen::Vector3d(0.85, 1.2, 1.02).asDiagonal() * r.transpose();
}

void write_turned_field(const std::string& path, bool upper_half_only) {
  formats::EurocCsvWriter out(path, true);
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  const Eigen::Matrix3d s_inverse = soft_iron().inverse();
  for (int k = 0; k < 6000; ++k) {
    Eigen::Vector3d u = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    if (upper_half_only) u.z() = std::abs(u.z());
    fusion::ImuSample s;
    s.timestamp_ns = 10'000'000LL * k;
    s.accel_m_s2 = Eigen::Vector3d(0, 0, 9.81);
    s.mag_uT = s_inverse * (50.0 * u) + kHardIron_uT + 0.2 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    out.write(s);
  }
  ASSERT_TRUE(out.flush());
}

TEST(CalibrateE2e, MagBlockGoesIntoTheConfigurationFile) {
  ScratchDir dir("calibrate-mag");
  write_turned_field(dir.file("turned.csv"), false);
  ImudProcess cmd(imuctl_binary(), {"calibrate", "mag", dir.file("turned.csv"), "--field", "50"}, dir.file("out.txt"));
  ASSERT_EQ(cmd.wait_exit(120s), 0) << read_text(dir.file("out.txt"));
  const std::string out = read_text(dir.file("out.txt"));
  const auto block = out.find("[device.calibration]");
  ASSERT_NE(block, std::string::npos) << out;
  EXPECT_NE(out.find("coverage 26 of 26 directions"), std::string::npos) << out;
  // The printed block, pasted under a [[device]] as the README says.
  const auto config = daemon::parse_config("[[device]]\nuri = \"sim:default\"\n" + out.substr(block), "imud.toml");
  const fusion::SensorCalibration& c = config.devices.at(0).tracker.calibration;
  EXPECT_LT((c.mag_hard_iron_uT - kHardIron_uT).norm(), 0.05) << out;
  EXPECT_LT((c.mag_soft_iron - soft_iron()).norm() / soft_iron().norm(), 2e-3) << out;
}

TEST(CalibrateE2e, MagHalfSphereFailsNamingTheMissingDirections) {
  ScratchDir dir("calibrate-half");
  write_turned_field(dir.file("half.csv"), true);
  ImudProcess cmd(imuctl_binary(), {"calibrate", "mag", dir.file("half.csv"), "--field", "50", "--min-coverage", "0.8"},
                  dir.file("out.txt"));
  EXPECT_EQ(cmd.wait_exit(120s), 1);
  const std::string out = read_text(dir.file("out.txt"));
  EXPECT_NE(out.find("directions"), std::string::npos) << out;
  EXPECT_NE(out.find("-z"), std::string::npos) << out;
  EXPECT_EQ(out.find("[device.calibration]"), std::string::npos) << out;
}

}  // namespace
}  // namespace imud::e2e
