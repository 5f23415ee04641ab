#include "imud/calib/sphere_coverage.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace imud::calib {
namespace {

struct Cell {
  Eigen::Vector3d direction;
  std::string name;
};

// Faces, then edges, then corners: the list of missing cells reads from the coarsest direction.
std::vector<Cell> make_cells() {
  std::vector<Cell> cells;
  for (int nonzero = 1; nonzero <= 3; ++nonzero)
    for (int x = -1; x <= 1; ++x)
      for (int y = -1; y <= 1; ++y)
        for (int z = -1; z <= 1; ++z) {
          if (std::abs(x) + std::abs(y) + std::abs(z) != nonzero) continue;
          std::string name;
          const std::array<int, 3> v{x, y, z};
          for (int k = 0; k < 3; ++k)
            if (v[k] != 0) name += std::string(v[k] > 0 ? "+" : "-") + "xyz"[k];
          cells.push_back({Eigen::Vector3d(x, y, z).normalized(), name});
        }
  return cells;
}

}  // namespace

SphereCoverage sphere_coverage(const std::vector<Eigen::Vector3d>& directions, int min_count, double min_share) {
  static const std::vector<Cell> cells = make_cells();
  std::vector<std::size_t> counts(cells.size(), 0);
  std::size_t used = 0;
  for (const auto& d : directions) {
    const double n = d.norm();
    if (!(n > 0.0) || !std::isfinite(n)) continue;
    const Eigen::Vector3d u = d / n;
    std::size_t best = 0;
    for (std::size_t k = 1; k < cells.size(); ++k)
      if (u.dot(cells[k].direction) > u.dot(cells[best].direction)) best = k;
    ++counts[best];
    ++used;
  }
  const double needed = std::max(static_cast<double>(min_count), min_share * static_cast<double>(used));
  SphereCoverage c;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (static_cast<double>(counts[k]) >= needed) ++c.cells_covered;
    else c.missing.push_back(cells[k].name);
  }
  return c;
}

std::string join_directions(const std::vector<std::string>& names, std::size_t limit) {
  std::string out;
  for (std::size_t k = 0; k < names.size() && k < limit; ++k) out += (k ? ", " : "") + names[k];
  if (names.size() > limit) out += " and " + std::to_string(names.size() - limit) + " more";
  return out;
}

}  // namespace imud::calib
