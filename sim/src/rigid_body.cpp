#include "imud/sim/rigid_body.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <stdexcept>
#include <string>

namespace imud::sim {

RigidBody::RigidBody(double mass_kg, const Mat3& inertia_body_kg_m2)
    : mass_kg_(mass_kg), inertia_body_(inertia_body_kg_m2) {
  if (!(mass_kg > 0.0) || !std::isfinite(mass_kg))
    throw std::invalid_argument("mass must be > 0, got " + std::to_string(mass_kg));
  if (!inertia_body_.allFinite()) throw std::invalid_argument("inertia must be finite");
  const double scale = inertia_body_.cwiseAbs().maxCoeff();
  if ((inertia_body_ - inertia_body_.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
    throw std::invalid_argument("inertia must be symmetric");
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(inertia_body_);
  const Vec3 moments = eig.eigenvalues();  // ascending
  if (!(moments.minCoeff() > 0.0)) throw std::invalid_argument("inertia must be positive definite");
  inertia_body_inv_ = inertia_body_.inverse();
}

Mat3 RigidBody::inertia_world_kg_m2(const Quat& q_world_body) const {
  const Mat3 R = fusion::to_matrix(q_world_body.normalized());
  return R * inertia_body_ * R.transpose();
}

Vec3 RigidBody::omega_world_rad_s(const RigidBodyState& s) const {
  const Mat3 R = fusion::to_matrix(s.q_world_body.normalized());
  return R * (inertia_body_inv_ * (R.transpose() * s.L_world_kg_m2_s));
}

Vec3 RigidBody::omega_body_rad_s(const RigidBodyState& s) const {
  const Mat3 R = fusion::to_matrix(s.q_world_body.normalized());
  return inertia_body_inv_ * (R.transpose() * s.L_world_kg_m2_s);
}

Vec3 RigidBody::angular_momentum_world(const Quat& q_world_body, const Vec3& omega_world_rad_s) const {
  return inertia_world_kg_m2(q_world_body) * omega_world_rad_s;
}

double RigidBody::kinetic_energy_J(const RigidBodyState& s) const {
  return 0.5 * s.P_world_kg_m_s.squaredNorm() / mass_kg_ + 0.5 * s.L_world_kg_m2_s.dot(omega_world_rad_s(s));
}

StateDerivative RigidBody::derivative(const RigidBodyState& s, const Wrench& w) const {
  StateDerivative d;
  d.v_world_m_s = velocity_world_m_s(s);
  const Vec3 omega_world = omega_world_rad_s(s);
  // World rates multiply from the left: q̇ = ½ [0, ω_world] ⊗ q.
  const Quat omega_quat(0.0, omega_world.x(), omega_world.y(), omega_world.z());
  d.q_dot_coeffs = 0.5 * (omega_quat * s.q_world_body).coeffs();
  d.force_world_N = w.force_world_N;
  d.torque_world_N_m = w.torque_world_N_m;
  return d;
}

}  // namespace imud::sim
