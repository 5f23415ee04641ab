#pragma once
// Core rotation math on Eigen: quaternions (Hamilton, unit, scalar first in every I/O), rotation
// matrices, axis-angle and rotation vectors (exp/log maps), SLERP and the angle between rotations.
//
// Frame convention: q_a_b rotates vectors from frame b into frame a, v_a = q_a_b ⊗ [0, v_b] ⊗ q_a_b*,
// and compositions chain as q_a_c = q_a_b * q_b_c.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>

namespace imud::fusion {

using Quat = Eigen::Quaterniond;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// The one order imud uses outside Eigen: [w, x, y, z]. Eigen's coeffs() is x, y, z, w; never let it
/// reach a file or a message.
using QuatWxyz = std::array<double, 4>;

Quat quat_from_wxyz(const QuatWxyz& wxyz);
QuatWxyz quat_to_wxyz(const Quat& q);

/// q⁻¹ = q* / ‖q‖² (the lecture prints ‖q‖; that is only right for unit q by accident of ‖q‖ = 1).
Quat inverse(const Quat& q);

/// v_a = q_a_b ⊗ [0, v_b] ⊗ q_a_b⁻¹, evaluated as a quaternion sandwich (the reference that R(q) is
/// tested against). q need not be unit.
Vec3 rotate_by_sandwich(const Quat& q_a_b, const Vec3& v_b);

/// The same rotation as a matrix: R(q) v_b = v_a. Eigen's toRotationMatrix, which is the transpose of
/// the lecture's printed matrix (see docs/design.md errata).
Mat3 to_matrix(const Quat& q_a_b);

/// Unit quaternion of a rotation matrix (Shepperd's method, as Eigen implements it), with w >= 0.
Quat from_matrix(const Mat3& R_a_b);

/// Same rotation with w >= 0: q and -q are one rotation; this picks the representative.
Quat canonical(const Quat& q);

/// Normalize to unit length; a zero or non-finite quaternion becomes identity rather than NaN.
Quat normalized_or_identity(const Quat& q);

struct AxisAngle {
  Vec3 axis = Vec3::UnitX();  // unit vector
  double angle_rad = 0.0;     // in [0, π]
};

Quat from_axis_angle(const Vec3& axis, double angle_rad);
/// Angle in [0, π]; at angle 0 the axis is arbitrary and reported as +x.
AxisAngle to_axis_angle(const Quat& q);

/// Exponential map: rotation vector θ·n (rad) to unit quaternion; Taylor series near 0.
Quat exp_rotation_vector(const Vec3& rotvec_rad);
/// Logarithm: unit quaternion to rotation vector with ‖·‖ in [0, π]; stable near 0 and near π.
Vec3 log_rotation_vector(const Quat& q);

/// The same maps on matrices: Rodrigues' formula, and its inverse through the quaternion (which stays
/// well conditioned at π, where the trace formula does not).
Mat3 matrix_from_rotation_vector(const Vec3& rotvec_rad);
Vec3 rotation_vector_from_matrix(const Mat3& R);

/// [v]× such that skew(a) b = a × b.
Mat3 skew(const Vec3& v);

/// Angle of the relative rotation a⁻¹ b, in [0, π], sign of either quaternion ignored.
double angle_between(const Quat& a, const Quat& b);

/// Spherical linear interpolation on the shorter arc: a (a⁻¹ b)^t, after flipping b when a·b < 0.
Quat slerp(const Quat& a, const Quat& b, double t);

/// Wrap an angle into (-π, π].
double wrap_pi(double angle_rad);

}  // namespace imud::fusion
