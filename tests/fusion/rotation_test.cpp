#include "imud/fusion/rotation.hpp"

#include "rotation_test_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace imud::fusion {
namespace {

using testing::hard_quaternions;
using testing::matrix_near;
using testing::random_quaternions;
using testing::same_rotation;
constexpr double pi = std::numbers::pi;

TEST(Quaternion, WxyzOrderIsScalarFirst) {
  const Quat q = quat_from_wxyz({0.1, 0.2, 0.3, 0.4});
  EXPECT_EQ(q.w(), 0.1);
  EXPECT_EQ(q.x(), 0.2);
  EXPECT_EQ(q.z(), 0.4);
  const QuatWxyz back = quat_to_wxyz(q);
  EXPECT_EQ(back, (QuatWxyz{0.1, 0.2, 0.3, 0.4}));
}

TEST(Quaternion, InverseDividesByNormSquared) {
  // Non-unit on purpose: q q⁻¹ = 1 holds only with q*/‖q‖² (the lecture's q*/‖q‖ gives ‖q‖ instead).
  const Quat q(1.0, 2.0, -3.0, 0.5);
  const Quat p = q * inverse(q);
  EXPECT_NEAR(p.w(), 1.0, 1e-15);
  EXPECT_NEAR(p.vec().norm(), 0.0, 1e-15);
  const Quat lecture(q.conjugate().coeffs() / q.norm());
  EXPECT_NEAR((q * lecture).w(), q.norm(), 1e-12);
}

TEST(Quaternion, MatrixRotatesLikeTheSandwich) {
  const Vec3 vs[] = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ(), Vec3(0.3, -2.0, 5.0)};
  for (const Quat& q : hard_quaternions()) {
    for (const Vec3& v : vs) {
      const Vec3 by_matrix = to_matrix(q) * v;
      const Vec3 by_sandwich = rotate_by_sandwich(q, v);
      EXPECT_LT((by_matrix - by_sandwich).norm(), 1e-14 * (1.0 + v.norm())) << testing::wxyz_text(q);
    }
  }
}

TEST(Quaternion, MatrixIsTransposeOfLecturePrint) {
  // 90° about z takes x to y. The lecture prints R01 = 2xy + 2wz, which would take x to −y.
  const Quat q = from_axis_angle(Vec3::UnitZ(), pi / 2);
  EXPECT_LT((to_matrix(q) * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-15);
  const Quat r = Quat(0.9, 0.1, -0.3, 0.2).normalized();
  const double w = r.w(), x = r.x(), y = r.y(), z = r.z();
  EXPECT_NEAR(to_matrix(r)(0, 1), 2 * x * y - 2 * w * z, 1e-15);
  EXPECT_NEAR(to_matrix(r)(1, 0), 2 * x * y + 2 * w * z, 1e-15);
}

TEST(Quaternion, FromMatrixRoundTripsAndIsCanonical) {
  for (const Quat& q : hard_quaternions()) {
    const Quat back = from_matrix(to_matrix(q));
    EXPECT_GE(back.w(), 0.0);
    EXPECT_TRUE(same_rotation(back, q, 1e-14));
  }
}

TEST(Quaternion, NormalizeNeverProducesNaN) {
  EXPECT_TRUE(normalized_or_identity(Quat(0, 0, 0, 0)).isApprox(Quat::Identity()));
  EXPECT_TRUE(normalized_or_identity(Quat(NAN, 0, 0, 0)).isApprox(Quat::Identity()));
  EXPECT_NEAR(normalized_or_identity(Quat(2, 0, 0, 0)).w(), 1.0, 0.0);
}

TEST(ExpLog, ExpOfAxisTimesAngleIsTheHalfAngleFormula) {
  for (const Vec3& axis : testing::hard_axes()) {
    for (double angle : testing::hard_angles_rad()) {
      const Quat q = exp_rotation_vector(angle * axis);
      EXPECT_NEAR(q.w(), std::cos(angle / 2), 4e-16);
      EXPECT_LT((q.vec() - std::sin(angle / 2) * axis).norm(), 4e-16);
      EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    }
  }
}

TEST(ExpLog, LogInvertsExpOverHardCases) {
  for (const Vec3& axis : testing::hard_axes()) {
    for (double angle : testing::hard_angles_rad()) {
      const Vec3 r = angle * axis;
      const Vec3 back = log_rotation_vector(exp_rotation_vector(r));
      if (angle < pi - 1e-6) {
        // Relative accuracy, including at 1e-12 rad where a naive acos(w) returns 0.
        EXPECT_LT((back - r).norm(), 1e-15 + 1e-14 * angle) << "angle " << angle;
      } else {
        // Near and at π the log is ±r; the rotation must be the same.
        EXPECT_NEAR(back.norm(), angle, 1e-9);
        EXPECT_TRUE(same_rotation(exp_rotation_vector(back), exp_rotation_vector(r), 1e-12));
      }
    }
  }
}

TEST(ExpLog, ExpInvertsLogForBothSigns) {
  for (const Quat& q : hard_quaternions()) {
    const Vec3 r = log_rotation_vector(q);
    EXPECT_LE(r.norm(), pi + 1e-15);
    EXPECT_TRUE(same_rotation(exp_rotation_vector(r), q, 1e-14));
  }
}

TEST(ExpLog, MatrixMapsMatchRodriguesAndQuaternions) {
  for (const Vec3& axis : testing::hard_axes()) {
    for (double angle : testing::hard_angles_rad()) {
      const Vec3 r = angle * axis;
      // Rodrigues written out independently: R = cos θ I + sin θ [n]× + (1 − cos θ) n nᵀ.
      const Mat3 rodrigues = std::cos(angle) * Mat3::Identity() + std::sin(angle) * skew(axis) +
                             (1.0 - std::cos(angle)) * axis * axis.transpose();
      EXPECT_TRUE(matrix_near(matrix_from_rotation_vector(r), rodrigues, 1e-15));
      EXPECT_TRUE(matrix_near(matrix_from_rotation_vector(r), to_matrix(exp_rotation_vector(r)), 1e-15));
      const Vec3 back = rotation_vector_from_matrix(rodrigues);
      EXPECT_TRUE(matrix_near(matrix_from_rotation_vector(back), rodrigues, 1e-14));
    }
  }
}

TEST(ExpLog, MatrixLogAtExactlyPi) {
  const Mat3 R = Vec3(1.0, -1.0, -1.0).asDiagonal();  // π about x
  const Vec3 r = rotation_vector_from_matrix(R);
  EXPECT_NEAR(std::abs(r.x()), pi, 1e-15);
  EXPECT_NEAR(r.y(), 0.0, 1e-15);
  EXPECT_NEAR(r.z(), 0.0, 1e-15);
}

TEST(AxisAngle, RoundTrip) {
  const AxisAngle aa = to_axis_angle(from_axis_angle(Vec3(0, 3, 4), 0.7));
  EXPECT_NEAR(aa.angle_rad, 0.7, 1e-15);
  EXPECT_LT((aa.axis - Vec3(0, 0.6, 0.8)).norm(), 1e-15);
  EXPECT_EQ(to_axis_angle(Quat::Identity()).angle_rad, 0.0);
  // Angle is reported in [0, π]: a rotation of −0.7 about n is +0.7 about −n.
  const AxisAngle neg = to_axis_angle(from_axis_angle(Vec3::UnitZ(), -0.7));
  EXPECT_NEAR(neg.angle_rad, 0.7, 1e-15);
  EXPECT_NEAR(neg.axis.z(), -1.0, 1e-15);
}

TEST(Composition, FramesChain) {
  // q_a_c = q_a_b * q_b_c: rotating by q_b_c then q_a_b.
  const Quat q_a_b = from_axis_angle(Vec3::UnitZ(), pi / 2);
  const Quat q_b_c = from_axis_angle(Vec3::UnitX(), pi / 2);
  const Vec3 v_c = Vec3::UnitY();
  // v_c = y; in b (90° about x): z; in a (90° about z): still z.
  EXPECT_LT((to_matrix(q_a_b * q_b_c) * v_c - Vec3::UnitZ()).norm(), 1e-15);
  EXPECT_LT((to_matrix(q_a_b) * (to_matrix(q_b_c) * v_c) - to_matrix(q_a_b * q_b_c) * v_c).norm(), 1e-15);
}

TEST(AngleBetween, IgnoresSignAndMeasuresRelativeRotation) {
  for (const Quat& q : random_quaternions(50, 7)) {
    EXPECT_NEAR(angle_between(q, Quat(-q.coeffs())), 0.0, 1e-15);
    for (double angle : testing::hard_angles_rad()) {
      const Quat p = q * from_axis_angle(Vec3(1, 2, 3), angle);
      EXPECT_NEAR(angle_between(q, p), angle, 1e-12);
      EXPECT_NEAR(angle_between(p, q), angle, 1e-12);
    }
  }
}

TEST(Slerp, EndpointsMidpointAndConstantRate) {
  const Quat a = Quat::Identity();
  const Quat b = from_axis_angle(Vec3::UnitZ(), pi / 2);
  EXPECT_TRUE(same_rotation(slerp(a, b, 0.0), a, 1e-15));
  EXPECT_TRUE(same_rotation(slerp(a, b, 1.0), b, 1e-15));
  EXPECT_TRUE(same_rotation(slerp(a, b, 0.5), from_axis_angle(Vec3::UnitZ(), pi / 4), 1e-15));
  for (const Quat& q : random_quaternions(20, 11)) {
    const Quat r = q * from_axis_angle(Vec3(-1, 0.5, 2), 2.5);
    const double total = angle_between(q, r);
    for (double t : {0.1, 0.25, 0.6, 0.9}) {
      EXPECT_NEAR(angle_between(q, slerp(q, r, t)), t * total, 1e-12);
      EXPECT_NEAR(angle_between(slerp(q, r, t), r), (1 - t) * total, 1e-12);
    }
  }
}

TEST(Slerp, TakesTheShorterArc) {
  // b and −b are the same rotation; slerp must not take the 2π − θ way round for either.
  const Quat a = Quat::Identity();
  const Quat b = from_axis_angle(Vec3::UnitY(), 3.0);
  const Quat minus_b(-b.coeffs());
  for (double t : {0.2, 0.5, 0.8}) {
    EXPECT_TRUE(same_rotation(slerp(a, b, t), slerp(a, minus_b, t), 1e-14));
    EXPECT_NEAR(angle_between(a, slerp(a, minus_b, t)), 3.0 * t, 1e-12);
  }
}

TEST(WrapPi, IntoHalfOpenInterval) {
  EXPECT_NEAR(wrap_pi(3 * pi / 2), -pi / 2, 1e-15);
  EXPECT_NEAR(wrap_pi(-3 * pi / 2), pi / 2, 1e-15);
  EXPECT_EQ(wrap_pi(pi), pi);
  EXPECT_EQ(wrap_pi(-pi), pi);
  EXPECT_NEAR(wrap_pi(100.0), 100.0 - 32 * pi, 1e-12);
}

TEST(Skew, IsTheCrossProduct) {
  const Vec3 a(1, -2, 3), b(0.5, 4, -1);
  EXPECT_LT((skew(a) * b - a.cross(b)).norm(), 1e-15);
}

}  // namespace
}  // namespace imud::fusion
