// Li and Griffiths' fit against ellipsoids written down by hand: points on the surface give back the
// centre and the shape exactly; points on a plane, too few points and a hyperboloid's points fail.
#include "imud/calib/ellipsoid_fit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <random>

namespace imud::calib {
namespace {

// x = c + R diag(a) u for unit u, so (x − c)ᵀ R diag(1/a²) Rᵀ (x − c) = 1.
std::vector<Eigen::Vector3d> surface(const Eigen::Vector3d& c, const Eigen::Matrix3d& r, const Eigen::Vector3d& axes,
                                     int n, unsigned seed, double noise = 0.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d u = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    out.push_back(c + r * axes.asDiagonal() * u + noise * Eigen::Vector3d(normal(rng), normal(rng), normal(rng)));
  }
  return out;
}

TEST(EllipsoidFit, RecoversCentreAndShapeOfAnExactEllipsoid) {
  const Eigen::Vector3d c(30.0, -12.0, 45.0);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d axes(40.0, 55.0, 48.0);
  const auto fit = fit_ellipsoid(surface(c, r, axes, 500, 1));
  ASSERT_TRUE(fit.ellipsoid) << fit.error;
  const Eigen::Matrix3d shape = r * axes.cwiseInverse().cwiseAbs2().asDiagonal() * r.transpose();
  EXPECT_LT((fit.ellipsoid->center - c).norm(), 1e-8);
  EXPECT_LT((fit.ellipsoid->shape - shape).norm() / shape.norm(), 1e-9);
}

TEST(EllipsoidFit, AxisAlignedSphereOfRadiusTwo) {
  // The six points ±2 on each axis and the eight (±2/√3, ...) corners: a sphere, radius 2, at (1, 1, 1).
  std::vector<Eigen::Vector3d> p;
  const double s = 2.0 / std::sqrt(3.0);
  for (int k = 0; k < 3; ++k)
    for (double sign : {-2.0, 2.0}) {
      Eigen::Vector3d v = Eigen::Vector3d::Ones();
      v[k] += sign;
      p.push_back(v);
    }
  for (double x : {-s, s})
    for (double y : {-s, s})
      for (double z : {-s, s}) p.push_back(Eigen::Vector3d(1 + x, 1 + y, 1 + z));
  const auto fit = fit_ellipsoid(p);
  ASSERT_TRUE(fit.ellipsoid) << fit.error;
  EXPECT_LT((fit.ellipsoid->center - Eigen::Vector3d::Ones()).norm(), 1e-12);
  EXPECT_LT((fit.ellipsoid->shape - 0.25 * Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(EllipsoidFit, NoisyPointsStayClose) {
  const Eigen::Vector3d c(-5.0, 8.0, 2.0);
  const auto fit = fit_ellipsoid(surface(c, Eigen::Matrix3d::Identity(), Eigen::Vector3d(50, 45, 52), 5000, 2, 0.3));
  ASSERT_TRUE(fit.ellipsoid) << fit.error;
  EXPECT_LT((fit.ellipsoid->center - c).norm(), 0.1);
}

TEST(EllipsoidFit, RefusesTooFewOrFlatPoints) {
  EXPECT_FALSE(fit_ellipsoid({Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()}).ellipsoid);
  std::vector<Eigen::Vector3d> flat;
  for (int k = 0; k < 100; ++k)
    flat.push_back(Eigen::Vector3d(std::cos(0.1 * k), std::sin(0.1 * k), 0.0) * (1.0 + 0.01 * (k % 7)));
  const auto fit = fit_ellipsoid(flat);
  EXPECT_FALSE(fit.ellipsoid);
  EXPECT_FALSE(fit.error.empty());
}

TEST(EllipsoidFit, NeverReturnsAHyperboloid) {
  // Points on x² + y² − z² = 1: the constraint keeps the answer an ellipsoid, or none at all.
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 20; ++i)
    for (int j = -5; j <= 5; ++j) {
      const double t = 2 * std::numbers::pi * i / 20.0, z = 0.3 * j, r = std::sqrt(1 + z * z);
      p.push_back(Eigen::Vector3d(r * std::cos(t), r * std::sin(t), z));
    }
  const auto fit = fit_ellipsoid(p);
  if (fit.ellipsoid) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(fit.ellipsoid->shape);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  }
}

}  // namespace
}  // namespace imud::calib
