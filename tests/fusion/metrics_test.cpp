#include "imud/fusion/metrics.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace imud::fusion {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

Quat about(const Vec3& axis, double deg) { return Quat(Eigen::AngleAxisd(deg * kDeg, axis.normalized())); }

TEST(OrientationError, PureHeadingAndPureTilt) {
  const Quat truth = about(Vec3(0.2, 0.5, 1.0), 70.0);
  // Heading error: the estimate is the truth turned about world z (left multiplication).
  const OrientationError h = orientation_error(about(Vec3::UnitZ(), 10.0) * truth, truth);
  EXPECT_NEAR(h.total_rad, 10 * kDeg, 1e-12);
  EXPECT_NEAR(h.heading_rad, 10 * kDeg, 1e-12);
  EXPECT_NEAR(h.inclination_rad, 0.0, 1e-7);
  const OrientationError t = orientation_error(about(Vec3::UnitX(), -7.0) * truth, truth);
  EXPECT_NEAR(t.total_rad, 7 * kDeg, 1e-12);
  EXPECT_NEAR(t.heading_rad, 0.0, 1e-12);
  EXPECT_NEAR(t.inclination_rad, 7 * kDeg, 1e-12);
  // The sign of either quaternion does not matter.
  const OrientationError s = orientation_error(Quat(-(about(Vec3::UnitZ(), 10.0) * truth).coeffs()), truth);
  EXPECT_NEAR(s.heading_rad, 10 * kDeg, 1e-12);
}

TEST(OrientationError, HeadingThenTiltSplitsExactly) {
  // e = R_x(tilt) R_z(heading): e_w = cos(t/2)cos(h/2), e_z = cos(t/2)sin(h/2), so BROAD's formulas
  // give heading h and inclination t exactly.
  const Quat e = about(Vec3::UnitX(), 12.0) * about(Vec3::UnitZ(), 30.0);
  const OrientationError r = orientation_error(e, Quat::Identity());
  EXPECT_NEAR(r.heading_rad, 30 * kDeg, 1e-12);
  EXPECT_NEAR(r.inclination_rad, 12 * kDeg, 1e-12);
}

TEST(CompareTrajectories, MatchesByTimeSkipsNanAndHonoursRanges) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<StampedOrientation> truth, est;
  for (int k = 0; k < 10; ++k) truth.push_back({k * 1000000LL, Quat::Identity()});
  truth[3].q_world_body = Quat(nan, nan, nan, nan);
  for (int k = 0; k < 10; ++k) est.push_back({k * 1000000LL + 100, about(Vec3::UnitZ(), k < 5 ? 2.0 : 4.0)});
  est.push_back({50000000, Quat::Identity()});  // no truth near it
  const std::vector<TimeRange> ranges{{0, 2500000}, {5000000, 8500000}};
  const TrajectoryErrors r = compare_trajectories(est, truth, ranges, 500);
  // Inside ranges: rows 0, 1, 2 (2°) and 5..8 (4°).
  EXPECT_EQ(r.matched, 7u);
  EXPECT_EQ(r.no_truth_row, 1u);
  EXPECT_EQ(r.outside_ranges, 3u);  // rows 3 (nan, but outside), 4, 9
  EXPECT_EQ(r.truth_missing, 0u);
  EXPECT_NEAR(r.heading_rmse_deg, std::sqrt((3 * 4.0 + 4 * 16.0) / 7.0), 1e-9);
  EXPECT_NEAR(r.inclination_rmse_deg, 0.0, 1e-5);
  const TrajectoryErrors all = compare_trajectories(est, truth, {}, 500);
  EXPECT_EQ(all.matched, 9u);
  EXPECT_EQ(all.truth_missing, 1u);
  EXPECT_EQ(compare_trajectories(est, truth, {}, 50).no_truth_row, 11u);
}

}  // namespace
}  // namespace imud::fusion
