#pragma once
// How much of the sphere of directions a set of vectors covers, counted on 26 cells: the directions
// of the cube's 6 faces, 12 edges and 8 corners (±x, +x−y, +x+y+z, ...). A vector belongs to the
// cell whose direction is nearest; a cell is covered once it holds a small share of the vectors, so
// that a few stray readings do not count as a pose. The names say in words which directions are
// missing ("+z", "-x+y", ...), in the vectors' own axes.

#include <Eigen/Core>

#include <string>
#include <vector>

namespace imud::calib {

struct SphereCoverage {
  int cells_covered = 0;
  static constexpr int kCells = 26;
  double fraction() const { return static_cast<double>(cells_covered) / kCells; }
  std::vector<std::string> missing;  // names of the cells not covered, faces first
};

/// `directions` need not be unit; zero vectors are ignored. A cell is covered when it holds at least
/// max(min_count, min_share × the number of vectors) of them.
SphereCoverage sphere_coverage(const std::vector<Eigen::Vector3d>& directions, int min_count = 3,
                               double min_share = 0.002);

/// "+x, -y+z, ..." (at most `limit` names, then "and N more").
std::string join_directions(const std::vector<std::string>& names, std::size_t limit = 12);

}  // namespace imud::calib
