#pragma once
// Closed-form motions for the integrator and filter tests, and ideal sensors derived from them.
//
// TwoAxisMotion: q(t) = exp(a(t)·n1) ⊗ exp(b(t)·n2), rotations by a(t) about n1 then b(t) about the
// moved n2 (unit axes, not parallel, so the body rate's axis changes all the time). With
// A = exp(a n1), B = exp(b n2): Ȧ = A ⊗ [0, ȧ n1 / 2], Ḃ = B ⊗ [0, ḃ n2 / 2], so
//   q* ⊗ q̇ = B* [0, ȧ n1 / 2] B + [0, ḃ n2 / 2]  ⇒  ω_body = 2 vec(q* ⊗ q̇) = ȧ R(B)ᵀ n1 + ḃ n2.
// a(t) = A_a sin(f_a t) + r_a t and b(t) = A_b sin(f_b t + p_b) with their derivatives written out.

#include "imud/fusion/imu_sample.hpp"
#include "imud/fusion/rotation.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <random>

namespace imud::fusion::testing {

struct TwoAxisMotion {
  Vec3 n1 = Vec3::UnitZ();
  Vec3 n2 = Vec3(1.0, 1.0, 0.0).normalized();
  double amp_a = 2.6, freq_a = 1.3, ramp_a = 0.8;  // ȧ max 4.18 rad/s
  double amp_b = 2.5, freq_b = 1.0, phase_b = 0.4;  // ḃ max 2.5 rad/s

  double a(double t) const { return amp_a * std::sin(freq_a * t) + ramp_a * t; }
  double a_dot(double t) const { return amp_a * freq_a * std::cos(freq_a * t) + ramp_a; }
  double b(double t) const { return amp_b * std::sin(freq_b * t + phase_b); }
  double b_dot(double t) const { return amp_b * freq_b * std::cos(freq_b * t + phase_b); }

  Quat q_world_body(double t) const {
    return Quat(Eigen::AngleAxisd(a(t), n1)) * Quat(Eigen::AngleAxisd(b(t), n2));
  }
  Vec3 omega_body_rad_s(double t) const {
    const Eigen::Matrix3d RB = Eigen::AngleAxisd(b(t), n2).toRotationMatrix();
    return a_dot(t) * (RB.transpose() * n1) + b_dot(t) * n2;
  }
};

/// Ideal and noisy sensors for a known q_world_body.
struct SensorModel {
  Vec3 gyro_bias_rad_s = Vec3::Zero();
  double gyro_noise_rad_s = 0.0;   // standard deviation per sample
  double accel_noise_m_s2 = 0.0;
  double mag_noise_uT = 0.0;
  Vec3 mag_world_uT = Vec3(0.0, 20.0, -44.0);  // ENU: north and down, Berlin-like dip ~65°
  bool with_mag = true;
  std::mt19937_64 rng{12345};

  Vec3 gauss3(double sigma) {
    std::normal_distribution<double> n(0.0, 1.0);
    return sigma * Vec3(n(rng), n(rng), n(rng));
  }

  /// accel_body = R(q)ᵀ (0, 0, g) (specific force, at rest it points up); mag_body = R(q)ᵀ m_world.
  ImuSample sample(std::int64_t t_ns, const Quat& q_world_body, const Vec3& omega_body_rad_s,
                   const Vec3& kinetic_accel_world_m_s2 = Vec3::Zero()) {
    ImuSample s;
    s.timestamp_ns = t_ns;
    s.gyro_rad_s = omega_body_rad_s + gyro_bias_rad_s + gauss3(gyro_noise_rad_s);
    const Eigen::Matrix3d Rt = q_world_body.toRotationMatrix().transpose();
    s.accel_m_s2 = Rt * (Vec3(0.0, 0.0, kStandardGravity_m_s2) + kinetic_accel_world_m_s2) +
                   gauss3(accel_noise_m_s2);
    if (with_mag) s.mag_uT = Rt * mag_world_uT + gauss3(mag_noise_uT);
    return s;
  }
};

inline double angle_deg(const Quat& a, const Quat& b) {
  const Quat d = a.normalized().conjugate() * b.normalized();
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w())) * 180.0 / 3.14159265358979323846;
}

}  // namespace imud::fusion::testing
