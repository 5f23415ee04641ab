#include "imud/calib/ellipsoid_fit.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <cmath>
#include <limits>

namespace imud::calib {

EllipsoidFitResult fit_ellipsoid(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 10) return {std::nullopt, "needs at least 10 points, got " + std::to_string(points.size())};
  // Centre and scale the points first: the scatter matrix holds fourth powers, and raw µT around an
  // offset of tens of µT would lose most digits. The fit is undone below.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  double scale = 0.0;
  for (const auto& p : points) scale += (p - mean).squaredNorm();
  scale = std::sqrt(scale / static_cast<double>(points.size()));
  if (!(scale > 0.0) || !std::isfinite(scale)) return {std::nullopt, "the points do not spread"};

  // Scatter matrix S = Σ d dᵀ of the design rows d = [x², y², z², 2yz, 2xz, 2xy, 2x, 2y, 2z, 1].
  Eigen::Matrix<double, 10, 10> scatter = Eigen::Matrix<double, 10, 10>::Zero();
  for (const auto& p : points) {
    const Eigen::Vector3d u = (p - mean) / scale;
    Eigen::Matrix<double, 10, 1> d;
    d << u.x() * u.x(), u.y() * u.y(), u.z() * u.z(), 2 * u.y() * u.z(), 2 * u.x() * u.z(), 2 * u.x() * u.y(),
        2 * u.x(), 2 * u.y(), 2 * u.z(), 1.0;
    scatter.selfadjointView<Eigen::Lower>().rankUpdate(d);
  }
  scatter = scatter.selfadjointView<Eigen::Lower>();
  const Eigen::Matrix<double, 6, 6> s11 = scatter.topLeftCorner<6, 6>();
  const Eigen::Matrix<double, 6, 4> s12 = scatter.topRightCorner<6, 4>();
  const Eigen::Matrix<double, 4, 4> s22 = scatter.bottomRightCorner<4, 4>();
  const Eigen::FullPivLU<Eigen::Matrix<double, 4, 4>> s22_lu(s22);
  if (!s22_lu.isInvertible()) return {std::nullopt, "the points lie on a plane or a line"};
  const Eigen::Matrix<double, 4, 6> s22_inv_s21 = s22_lu.solve(s12.transpose());

  // The constraint matrix C1 for k = 4 (Li and Griffiths, eq. 7): v1ᵀ C1 v1 = 4J − I².
  Eigen::Matrix<double, 6, 6> c1 = Eigen::Matrix<double, 6, 6>::Zero();
  c1.topLeftCorner<3, 3>().setConstant(1.0);  // k/2 − 1 = 1 off the diagonal
  c1.diagonal().head<3>().setConstant(-1.0);
  c1.diagonal().tail<3>().setConstant(-4.0);  // −k
  // (S11 − S12 S22⁻¹ S21) v1 = λ C1 v1, with C1 invertible for k = 4. The ellipsoid is the
  // eigenvector of the largest eigenvalue (the paper's theorem; λ = 0 for points exactly on one), and
  // it must satisfy the constraint, v1ᵀ C1 v1 > 0.
  const Eigen::Matrix<double, 6, 6> reduced = s11 - s12 * s22_inv_s21;
  const Eigen::Matrix<double, 6, 6> m = c1.inverse() * reduced;
  Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>> eig(m);
  if (eig.info() != Eigen::Success) return {std::nullopt, "eigen decomposition failed"};
  int best = 0;
  for (int i = 1; i < 6; ++i)
    if (eig.eigenvalues()[i].real() > eig.eigenvalues()[best].real()) best = i;
  const Eigen::Matrix<double, 6, 1> v1_check = eig.eigenvectors().col(best).real();
  if (!(v1_check.dot(c1 * v1_check) > 0.0)) return {std::nullopt, "no ellipsoid fits the points (too few directions?)"};
  const Eigen::Matrix<double, 6, 1> v1 = eig.eigenvectors().col(best).real();
  const Eigen::Matrix<double, 4, 1> v2 = -s22_inv_s21 * v1;

  Eigen::Matrix3d a;
  a << v1[0], v1[5], v1[4], v1[5], v1[1], v1[3], v1[4], v1[3], v1[2];
  const Eigen::Vector3d n(v2[0], v2[1], v2[2]);
  const double d = v2[3];
  const Eigen::LDLT<Eigen::Matrix3d> a_ldlt(a);
  if (a_ldlt.info() != Eigen::Success) return {std::nullopt, "degenerate quadric"};
  // uᵀ A u + 2 nᵀ u + d = 0  ⇔  (u − c)ᵀ A (u − c) = cᵀ A c − d, with c = −A⁻¹ n.
  const Eigen::Vector3d c = -a_ldlt.solve(n);
  const double rhs = c.dot(a * c) - d;
  Eigen::Matrix3d shape = a / rhs;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> shape_eig(shape);
  if (shape_eig.info() != Eigen::Success || !(shape_eig.eigenvalues().minCoeff() > 0.0))
    return {std::nullopt, "the fitted quadric is not an ellipsoid"};
  // Back to the caller's units: u = (x − mean) / scale.
  Ellipsoid e;
  e.center = mean + scale * c;
  e.shape = shape / (scale * scale);
  return {e, {}};
}

}  // namespace imud::calib
