#pragma once
// Rigid-body core after the lecture: state Y = [x, q, P, L] and its time derivative.
//
//   v = P / m
//   ω_world = I_world⁻¹ L = R I_body⁻¹ Rᵀ L      (the lecture prints Rᵀ I_body⁻¹ R: wrong, see
//                                                 docs/design.md errata; world inertia is R I_body Rᵀ)
//   q̇ = ½ [0, ω_world] ⊗ q  (= ½ q ⊗ [0, ω_body])
//   Ṗ = Σ F_i,   L̇ = Σ (r_i − x) × F_i + Σ τ_j
//
// x is the centre of mass. Everything is in SI units; frames are in the names.

#include "imud/fusion/rotation.hpp"

namespace imud::sim {

using fusion::Mat3;
using fusion::Quat;
using fusion::Vec3;

struct RigidBodyState {
  Vec3 x_world_m = Vec3::Zero();          // centre of mass
  Quat q_world_body = Quat::Identity();   // unit
  Vec3 P_world_kg_m_s = Vec3::Zero();     // linear momentum
  Vec3 L_world_kg_m2_s = Vec3::Zero();    // angular momentum about the centre of mass
};

/// Net force and net torque about the centre of mass, both in the world frame.
struct Wrench {
  Vec3 force_world_N = Vec3::Zero();
  Vec3 torque_world_N_m = Vec3::Zero();
};

/// Ẏ. q̇ is kept as Eigen's (x, y, z, w) coefficient vector: it is not a rotation, just a tangent.
struct StateDerivative {
  Vec3 v_world_m_s = Vec3::Zero();
  Eigen::Vector4d q_dot_coeffs = Eigen::Vector4d::Zero();
  Vec3 force_world_N = Vec3::Zero();
  Vec3 torque_world_N_m = Vec3::Zero();
};

class RigidBody {
 public:
  /// Throws std::invalid_argument unless mass > 0 and the inertia is symmetric positive definite.
  RigidBody(double mass_kg, const Mat3& inertia_body_kg_m2);

  double mass_kg() const { return mass_kg_; }
  const Mat3& inertia_body_kg_m2() const { return inertia_body_; }
  const Mat3& inertia_body_inverse() const { return inertia_body_inv_; }

  /// R I_body Rᵀ.
  Mat3 inertia_world_kg_m2(const Quat& q_world_body) const;
  Vec3 velocity_world_m_s(const RigidBodyState& s) const { return s.P_world_kg_m_s / mass_kg_; }
  /// R I_body⁻¹ Rᵀ L. q need not be unit (RK4 stages are not): it is normalized first.
  Vec3 omega_world_rad_s(const RigidBodyState& s) const;
  /// I_body⁻¹ Rᵀ L: what a gyro fixed to the body measures.
  Vec3 omega_body_rad_s(const RigidBodyState& s) const;
  /// L = R I_body Rᵀ ω_world, for setting up initial conditions from an angular velocity.
  Vec3 angular_momentum_world(const Quat& q_world_body, const Vec3& omega_world_rad_s) const;
  /// ½ Pᵀ P / m + ½ Lᵀ ω.
  double kinetic_energy_J(const RigidBodyState& s) const;

  StateDerivative derivative(const RigidBodyState& s, const Wrench& w) const;

 private:
  double mass_kg_;
  Mat3 inertia_body_;
  Mat3 inertia_body_inv_;
};

}  // namespace imud::sim
