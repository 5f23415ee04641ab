#pragma once
// Shared helpers for the rotation tests: the hard cases, and assertions that print both sides.

#include "imud/fusion/rotation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <vector>

namespace imud::fusion::testing {

inline std::string wxyz_text(const Quat& q) {
  std::ostringstream s;
  s.precision(17);
  s << "[" << q.w() << ", " << q.x() << ", " << q.y() << ", " << q.z() << "]";
  return s.str();
}

/// Same rotation (either sign) within tol_rad.
inline ::testing::AssertionResult same_rotation(const Quat& a, const Quat& b, double tol_rad) {
  const Quat d = a.normalized().conjugate() * b.normalized();
  const double angle = 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
  if (angle <= tol_rad) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "a = " << wxyz_text(a) << "\n  b = " << wxyz_text(b)
                                       << "\n  differ by " << angle << " rad (tol " << tol_rad << ")";
}

inline ::testing::AssertionResult matrix_near(const Mat3& a, const Mat3& b, double tol) {
  const double diff = (a - b).cwiseAbs().maxCoeff();
  if (diff <= tol) return ::testing::AssertionSuccess();
  std::ostringstream s;
  s.precision(12);
  s << "A =\n" << a << "\nB =\n" << b << "\nA - B =\n" << (a - b) << "\nmax |A - B| = " << diff;
  return ::testing::AssertionFailure() << s.str();
}

/// Rotation angles that break naive formulas: 0, tiny, moderate, near π and exactly π.
inline std::vector<double> hard_angles_rad() {
  constexpr double pi = std::numbers::pi;
  return {0.0, 1e-12, 1e-8, 1e-5, 1e-3, 0.5, 1.0, pi / 2, 2.0, pi - 1e-3, pi - 1e-6, pi - 1e-9, pi};
}

inline std::vector<Vec3> hard_axes() {
  return {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ(), -Vec3::UnitZ(), Vec3(1, 1, 1).normalized(),
          Vec3(0.3, -0.7, 0.2).normalized(), Vec3(1e-9, 1.0, -1e-9).normalized()};
}

/// Hard cases as quaternions, both signs of each.
inline std::vector<Quat> hard_quaternions() {
  std::vector<Quat> out;
  for (const Vec3& axis : hard_axes()) {
    for (double angle : hard_angles_rad()) {
      const double h = angle / 2.0;
      const Quat q(std::cos(h), std::sin(h) * axis.x(), std::sin(h) * axis.y(), std::sin(h) * axis.z());
      out.push_back(q);
      out.push_back(Quat(-q.coeffs()));
    }
  }
  return out;
}

inline std::vector<Quat> random_quaternions(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Quat> out;
  for (std::size_t k = 0; k < n; ++k) out.push_back(Quat(g(rng), g(rng), g(rng), g(rng)).normalized());
  return out;
}

}  // namespace imud::fusion::testing
