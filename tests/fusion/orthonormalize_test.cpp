#include "imud/fusion/orthonormalize.hpp"

#include "rotation_test_helpers.hpp"

#include <gtest/gtest.h>

#include <random>

namespace imud::fusion {
namespace {

using testing::matrix_near;

Mat3 drifted(const Mat3& R, double amount, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, amount);
  Mat3 noise;
  for (int i = 0; i < 9; ++i) noise(i) = g(rng);
  return R + noise;
}

TEST(Orthonormalize, GramSchmidtGivesARotationKeepingColumnZero) {
  for (const Quat& q : testing::random_quaternions(50, 21)) {
    const Mat3 M = drifted(to_matrix(q), 1e-2, 1);
    const Mat3 R = gram_schmidt(M);
    EXPECT_LT(orthonormality_error(R), 1e-14);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    EXPECT_LT((R.col(0) - M.col(0).normalized()).norm(), 1e-15);
  }
}

TEST(Orthonormalize, NearestRotationUndoesASymmetricStretch) {
  // Polar decomposition: for M = R S with S symmetric positive definite, the nearest rotation is R.
  for (const Quat& q : testing::random_quaternions(50, 22)) {
    Mat3 A = drifted(Mat3::Zero(), 0.2, 2);
    const Mat3 S = Mat3::Identity() + 0.5 * (A + A.transpose()) * 0.5;
    const Mat3 R = to_matrix(q);
    EXPECT_TRUE(matrix_near(nearest_rotation(R * S), R, 1e-12));
  }
}

TEST(Orthonormalize, NearestIsNoFartherThanGramSchmidt) {
  for (const Quat& q : testing::random_quaternions(50, 23)) {
    const Mat3 M = drifted(to_matrix(q), 5e-2, 3);
    const Mat3 N = nearest_rotation(M);
    EXPECT_LT(orthonormality_error(N), 1e-13);
    EXPECT_NEAR(N.determinant(), 1.0, 1e-13);
    EXPECT_LE((N - M).norm(), (gram_schmidt(M) - M).norm() + 1e-15);
  }
}

TEST(Orthonormalize, NearestRotationOfAReflectionHasPositiveDeterminant) {
  const Mat3 M = Vec3(1.0, 1.0, -1.0).asDiagonal();
  EXPECT_NEAR(nearest_rotation(M).determinant(), 1.0, 1e-14);
}

TEST(Orthonormalize, RepeatedMultiplicationDriftsAndIsRepaired) {
  // The lecture's motivation: products of many slightly wrong rotations leave SO(3).
  Mat3 R = Mat3::Identity();
  const Mat3 step = matrix_from_rotation_vector(Vec3(1e-3, 2e-3, -1e-3)) * (1.0 + 1e-7);
  for (int k = 0; k < 10000; ++k) R = R * step;
  EXPECT_GT(orthonormality_error(R), 1e-4);
  EXPECT_LT(orthonormality_error(nearest_rotation(R)), 1e-13);
}

}  // namespace
}  // namespace imud::fusion
