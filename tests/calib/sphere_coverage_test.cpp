// The 26 direction cells: the six axes alone cover six cells, a full sphere covers all, a hemisphere
// misses the other side and names it.
#include "imud/calib/sphere_coverage.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace imud::calib {
namespace {

std::vector<Eigen::Vector3d> random_directions(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < n; ++k) out.emplace_back(normal(rng), normal(rng), normal(rng));
  return out;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

TEST(SphereCoverage, FullSphereCoversEveryCell) {
  const auto c = sphere_coverage(random_directions(20000, 1));
  EXPECT_EQ(c.cells_covered, 26);
  EXPECT_DOUBLE_EQ(c.fraction(), 1.0);
  EXPECT_TRUE(c.missing.empty());
}

TEST(SphereCoverage, SixAxesCoverTheSixFaces) {
  std::vector<Eigen::Vector3d> d;
  for (int k = 0; k < 3; ++k)
    for (double s : {-1.0, 1.0})
      for (int repeat = 0; repeat < 10; ++repeat) d.push_back(s * Eigen::Vector3d::Unit(k));
  const auto c = sphere_coverage(d);
  EXPECT_EQ(c.cells_covered, 6);
  EXPECT_EQ(c.missing.size(), 20u);
  EXPECT_EQ(c.missing.front(), "-x-y");  // faces covered, so the list starts with the edges
}

TEST(SphereCoverage, UpperHemisphereMissesTheLowerCellsByName) {
  auto d = random_directions(20000, 2);
  for (auto& v : d) v.z() = std::abs(v.z());
  const auto c = sphere_coverage(d);
  // Nine cells have z < 0 (−z, four edges, four corners); the equator's eight keep half their share.
  EXPECT_EQ(c.cells_covered, 17);
  EXPECT_TRUE(contains(c.missing, "-z"));
  EXPECT_TRUE(contains(c.missing, "+x-z"));
  EXPECT_TRUE(contains(c.missing, "-x-y-z"));
  EXPECT_FALSE(contains(c.missing, "+z"));
  EXPECT_EQ(c.missing.front(), "-z");
}

TEST(SphereCoverage, AFewStrayReadingsDoNotCount) {
  auto d = random_directions(20000, 3);
  for (auto& v : d) v.z() = std::abs(v.z());
  d.push_back(Eigen::Vector3d(0, 0, -1));
  d.push_back(Eigen::Vector3d(0, 0, -1));
  EXPECT_TRUE(contains(sphere_coverage(d).missing, "-z"));
}

TEST(SphereCoverage, JoinNamesWithALimit) {
  EXPECT_EQ(join_directions({"+x", "-y"}), "+x, -y");
  EXPECT_EQ(join_directions({"+x", "-y", "+z"}, 2), "+x, -y and 1 more");
}

}  // namespace
}  // namespace imud::calib
