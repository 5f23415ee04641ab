#pragma once
// Ellipsoid-specific least-squares fit: Li and Griffiths, "Least squares ellipsoid specific fitting",
// Proc. Geometric Modeling and Processing 2004, pp. 335–340. The general quadric
//   a x² + b y² + c z² + 2f yz + 2g xz + 2h xy + 2p x + 2q y + 2r z + d = 0
// is fitted in the algebraic least-squares sense under the constraint 4J − I² = 1 (k = 4), which
// holds only for ellipsoids (I = a + b + c, J = ab + bc + ca − f² − g² − h²): the fit cannot return
// a hyperboloid however the points lie. With k = 4 the constraint admits every ellipsoid whose
// shortest semi-axis is at least half its longest, far beyond any magnetometer's soft iron.

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace imud::calib {

struct Ellipsoid {
  Eigen::Vector3d center;
  /// (x − center)ᵀ shape (x − center) = 1 on the surface; symmetric positive definite.
  Eigen::Matrix3d shape;
};

struct EllipsoidFitResult {
  std::optional<Ellipsoid> ellipsoid;
  std::string error;  // why not, when ellipsoid is empty
};

/// Needs at least 10 points not on one quadric of lower rank (in practice: spread over the surface).
EllipsoidFitResult fit_ellipsoid(const std::vector<Eigen::Vector3d>& points);

}  // namespace imud::calib
