#pragma once
// A known hard and soft iron for the tests, drawn from a seed: h of 20–60 µT in a random direction,
// S = R diag(λ) Rᵀ with λ in [0.8, 1.25] and R a random rotation. Readings are distorted by the
// inverse of the model the calibration fits, m_raw = S⁻¹ m + h, so (h, S) is the true calibration.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <random>

namespace imud::calib::test {

struct KnownDistortion {
  Eigen::Vector3d hard_iron_uT;
  Eigen::Matrix3d soft_iron;  // the calibration's S; the distortion applies its inverse
  Eigen::Matrix3d soft_iron_inverse;

  explicit KnownDistortion(unsigned seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> h_norm(20.0, 60.0), eigen(0.8, 1.25);
    // One draw per statement: the order of a call's arguments is unspecified (g++ and clang++ draw
    // them in opposite orders, so `Vector3d(d(rng), d(rng), d(rng))` gave each compiler its own
    // distortion). Last component first, the order the documented seeds' tables were made in.
    const auto draw = [&rng](auto& distribution, int n) {
      Eigen::Vector4d v = Eigen::Vector4d::Zero();
      for (int k = n - 1; k >= 0; --k) v(k) = distribution(rng);
      return v;
    };
    const Eigen::Vector3d dir = draw(normal, 3).head<3>();
    hard_iron_uT = h_norm(rng) * dir.normalized();
    const Eigen::Vector4d wxyz = draw(normal, 4);
    const Eigen::Quaterniond axes = Eigen::Quaterniond(wxyz(0), wxyz(1), wxyz(2), wxyz(3)).normalized();
    const Eigen::Matrix3d r = axes.toRotationMatrix();
    const Eigen::Vector3d lambda = draw(eigen, 3).head<3>();
    soft_iron = r * lambda.asDiagonal() * r.transpose();
    soft_iron_inverse = soft_iron.inverse();
  }
  Eigen::Vector3d distort(const Eigen::Vector3d& m_uT) const { return soft_iron_inverse * m_uT + hard_iron_uT; }
};

inline double relative_frobenius(const Eigen::Matrix3d& got, const Eigen::Matrix3d& truth) {
  return (got - truth).norm() / truth.norm();
}

}  // namespace imud::calib::test
