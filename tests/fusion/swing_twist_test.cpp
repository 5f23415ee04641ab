#include "imud/fusion/swing_twist.hpp"

#include "rotation_test_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace imud::fusion {
namespace {

using testing::same_rotation;
constexpr double pi = std::numbers::pi;

TEST(SwingTwist, RecomposesWithTwistAlongAndSwingAcrossTheAxis) {
  for (const Vec3& axis : testing::hard_axes()) {
    for (const Quat& q : testing::random_quaternions(100, 5)) {
      const SwingTwist st = swing_twist(q, axis);
      EXPECT_TRUE(same_rotation(st.swing * st.twist, q, 1e-12));
      EXPECT_LT(st.twist.vec().cross(axis).norm(), 1e-12);  // twist ∥ axis
      EXPECT_LT(std::abs(st.swing.vec().dot(axis)), 1e-12);  // swing ⊥ axis
    }
  }
}

TEST(SwingTwist, PureTwistAndPureSwing) {
  const Vec3 axis = Vec3(1, 2, 2) / 3.0;
  const SwingTwist twist_only = swing_twist(from_axis_angle(axis, 1.1), axis);
  EXPECT_NEAR(twist_only.twist_angle_rad, 1.1, 1e-14);
  EXPECT_NEAR(twist_only.swing_angle_rad, 0.0, 1e-14);
  const Vec3 across = axis.unitOrthogonal();
  const SwingTwist swing_only = swing_twist(from_axis_angle(across, -0.8), axis);
  EXPECT_NEAR(swing_only.swing_angle_rad, 0.8, 1e-14);
  EXPECT_NEAR(swing_only.twist_angle_rad, 0.0, 1e-14);
}

TEST(SwingTwist, SwingAngleIsTheTiltOfTheAxis) {
  for (const Quat& q : testing::random_quaternions(100, 9)) {
    const Vec3 axis = Vec3::UnitX();
    const double tilt = std::acos(std::clamp((to_matrix(q) * axis).dot(axis), -1.0, 1.0));
    EXPECT_NEAR(swing_twist(q, axis).swing_angle_rad, tilt, 1e-7);
  }
}

TEST(SwingTwist, LectureClosedFormsForTheXAxis) {
  // Cone: (1 − cos θ)/2 = y² + z²; twist: tan(φ/2) = x / w (lecture, "Quaternion constraints").
  for (const Quat& q_any : testing::random_quaternions(100, 13)) {
    const Quat q = canonical(q_any);
    const SwingTwist st = swing_twist(q, Vec3::UnitX());
    EXPECT_NEAR((1 - std::cos(st.swing_angle_rad)) / 2, q.y() * q.y() + q.z() * q.z(), 1e-12);
    EXPECT_NEAR(std::tan(st.twist_angle_rad / 2), q.x() / q.w(), 1e-9 * (1 + std::abs(q.x() / q.w())));
  }
}

TEST(SwingTwist, SwingOfExactlyPiHasIdentityTwist) {
  const SwingTwist st = swing_twist(from_axis_angle(Vec3::UnitY(), pi), Vec3::UnitX());
  EXPECT_TRUE(same_rotation(st.twist, Quat::Identity(), 0.0));
  EXPECT_NEAR(st.swing_angle_rad, pi, 1e-15);
}

TEST(JointLimits, InsideIsUnchanged) {
  const JointLimits lim{Vec3::UnitX(), 80 * pi / 180, -0.5, 0.5};
  const Quat q = from_axis_angle(Vec3::UnitY(), 0.6) * from_axis_angle(Vec3::UnitX(), 0.2);
  EXPECT_TRUE(within_limits(q, lim));
  EXPECT_TRUE(same_rotation(clamp_to_limits(q, lim), q, 1e-12));
}

TEST(JointLimits, ConeAndTwistAreClampedSeparately) {
  const double cone = 80 * pi / 180;  // the lecture's hip: no more than 80° of abduction
  const JointLimits lim{Vec3::UnitX(), cone, -0.3, 0.3};
  const Vec3 swing_dir = Vec3(0, 0.6, -0.8);
  const Quat q = from_axis_angle(swing_dir, 2.0) * from_axis_angle(Vec3::UnitX(), 1.0);
  EXPECT_FALSE(within_limits(q, lim));
  const Quat c = clamp_to_limits(q, lim);
  EXPECT_TRUE(within_limits(c, JointLimits{Vec3::UnitX(), cone + 1e-9, -0.3 - 1e-9, 0.3 + 1e-9}));
  const SwingTwist st = swing_twist(c, Vec3::UnitX());
  EXPECT_NEAR(st.swing_angle_rad, cone, 1e-12);
  EXPECT_NEAR(st.twist_angle_rad, 0.3, 1e-12);
  // The swing keeps its direction: the axis tilts in the same plane, just less far.
  EXPECT_TRUE(same_rotation(st.swing, from_axis_angle(swing_dir, cone), 1e-12));
}

TEST(JointLimits, TheLectureHipMatrixViolatesTheCone) {
  // The lecture asks whether this hip rotation exceeds 80° of abduction ("hard to tell!").
  Mat3 R;
  R << -0.069, 0.012, 0.998, 0.601, 0.799, 0.032, -0.796, 0.601, -0.062;
  // Its x axis goes to R·x = (−0.069, 0.601, −0.796): tilted acos(−0.069) ≈ 94° from x.
  const Quat q = from_matrix(R);
  const SwingTwist st = swing_twist(q, Vec3::UnitX());
  EXPECT_NEAR(st.swing_angle_rad, std::acos(-0.069), 2e-3);
  EXPECT_FALSE(within_limits(q, JointLimits{Vec3::UnitX(), 80 * pi / 180, -pi, pi}));
}

}  // namespace
}  // namespace imud::fusion
