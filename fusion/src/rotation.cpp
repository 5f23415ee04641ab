#include "imud/fusion/rotation.hpp"

#include <cmath>
#include <numbers>

namespace imud::fusion {

namespace {
// Below this angle (rad) the series expansions are used: their truncation error is ~θ⁴/3840, far
// below double precision, while the closed forms lose digits to cancellation.
constexpr double kSmallAngleRad = 1e-4;
}  // namespace

Quat quat_from_wxyz(const QuatWxyz& wxyz) { return Quat(wxyz[0], wxyz[1], wxyz[2], wxyz[3]); }

QuatWxyz quat_to_wxyz(const Quat& q) { return {q.w(), q.x(), q.y(), q.z()}; }

Quat inverse(const Quat& q) {
  const double norm_sq = q.squaredNorm();
  const Quat c = q.conjugate();
  return Quat(c.coeffs() / norm_sq);
}

Vec3 rotate_by_sandwich(const Quat& q_a_b, const Vec3& v_b) {
  const Quat p(0.0, v_b.x(), v_b.y(), v_b.z());
  const Quat r = q_a_b * p * inverse(q_a_b);
  return r.vec();
}

Mat3 to_matrix(const Quat& q_a_b) { return q_a_b.normalized().toRotationMatrix(); }

Quat from_matrix(const Mat3& R_a_b) { return canonical(Quat(R_a_b).normalized()); }

Quat canonical(const Quat& q) { return q.w() < 0.0 ? Quat(-q.coeffs()) : q; }

Quat normalized_or_identity(const Quat& q) {
  const double n = q.norm();
  if (!std::isfinite(n) || n < 1e-300) return Quat::Identity();
  return Quat(q.coeffs() / n);
}

Quat from_axis_angle(const Vec3& axis, double angle_rad) {
  return Quat(Eigen::AngleAxisd(angle_rad, axis.normalized()));
}

AxisAngle to_axis_angle(const Quat& q) {
  const Vec3 rotvec = log_rotation_vector(q);
  const double angle = rotvec.norm();
  if (angle == 0.0) return {Vec3::UnitX(), 0.0};
  return {rotvec / angle, angle};
}

Quat exp_rotation_vector(const Vec3& rotvec_rad) {
  const double theta = rotvec_rad.norm();
  const double half = 0.5 * theta;
  double sin_half_over_theta;  // sin(θ/2)/θ
  if (theta < kSmallAngleRad) {
    sin_half_over_theta = 0.5 - theta * theta / 48.0;
  } else {
    sin_half_over_theta = std::sin(half) / theta;
  }
  const Vec3 v = sin_half_over_theta * rotvec_rad;
  return Quat(std::cos(half), v.x(), v.y(), v.z());
}

Vec3 log_rotation_vector(const Quat& q_in) {
  const Quat q = canonical(q_in.normalized());
  const double n = q.vec().norm();  // sin(θ/2)
  const double w = q.w();           // cos(θ/2) >= 0
  // θ = 2 atan2(n, w) is well conditioned everywhere on [0, π]; only θ/n needs care near 0.
  double theta_over_n;
  if (n < kSmallAngleRad) {
    theta_over_n = 2.0 / w * (1.0 - n * n / (3.0 * w * w));
  } else {
    theta_over_n = 2.0 * std::atan2(n, w) / n;
  }
  return theta_over_n * q.vec();
}

Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Mat3 matrix_from_rotation_vector(const Vec3& rotvec_rad) {
  const double theta = rotvec_rad.norm();
  const Mat3 K = skew(rotvec_rad);
  double a;  // sin θ / θ
  double b;  // (1 - cos θ) / θ²
  if (theta < kSmallAngleRad) {
    const double t2 = theta * theta;
    a = 1.0 - t2 / 6.0;
    b = 0.5 - t2 / 24.0;
  } else {
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / (theta * theta);
  }
  return Mat3::Identity() + a * K + b * K * K;
}

Vec3 rotation_vector_from_matrix(const Mat3& R) { return log_rotation_vector(from_matrix(R)); }

double angle_between(const Quat& a, const Quat& b) {
  const Quat d = a.conjugate() * b;
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

Quat slerp(const Quat& a, const Quat& b_in, double t) {
  const Quat b = a.dot(b_in) < 0.0 ? Quat(-b_in.coeffs()) : b_in;
  const Quat delta = a.conjugate() * b;
  return a * exp_rotation_vector(t * log_rotation_vector(delta));
}

double wrap_pi(double angle_rad) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  double r = std::remainder(angle_rad, two_pi);  // in [-π, π]
  if (r <= -std::numbers::pi) r += two_pi;
  return r;
}

}  // namespace imud::fusion
