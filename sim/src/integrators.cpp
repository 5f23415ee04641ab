#include "imud/sim/integrators.hpp"

namespace imud::sim {

namespace {

Quat quat_from_coeffs(const Eigen::Vector4d& xyzw) { return Quat(xyzw(3), xyzw(0), xyzw(1), xyzw(2)); }

/// s + a·d, without normalizing q (RK4 stages evaluate the derivative on the raw sum).
RigidBodyState add_scaled(const RigidBodyState& s, double a, const StateDerivative& d) {
  RigidBodyState out;
  out.x_world_m = s.x_world_m + a * d.v_world_m_s;
  out.q_world_body = quat_from_coeffs(s.q_world_body.coeffs() + a * d.q_dot_coeffs);
  out.P_world_kg_m_s = s.P_world_kg_m_s + a * d.force_world_N;
  out.L_world_kg_m2_s = s.L_world_kg_m2_s + a * d.torque_world_N_m;
  return out;
}

RigidBodyState explicit_euler(const RigidBody& body, const RigidBodyState& s, std::int64_t t_ns, double h,
                              const WrenchFunction& wrench) {
  RigidBodyState out = add_scaled(s, h, body.derivative(s, wrench(t_ns, s)));
  out.q_world_body = fusion::normalized_or_identity(out.q_world_body);
  return out;
}

RigidBodyState semi_implicit_euler(const RigidBody& body, const RigidBodyState& s, std::int64_t t_ns, double h,
                                   const WrenchFunction& wrench) {
  const Wrench w = wrench(t_ns, s);
  RigidBodyState out = s;
  out.P_world_kg_m_s = s.P_world_kg_m_s + h * w.force_world_N;
  out.L_world_kg_m2_s = s.L_world_kg_m2_s + h * w.torque_world_N_m;
  out.x_world_m = s.x_world_m + h * out.P_world_kg_m_s / body.mass_kg();
  // ω from the new L, in the orientation we step from.
  RigidBodyState for_omega = s;
  for_omega.L_world_kg_m2_s = out.L_world_kg_m2_s;
  const Vec3 omega_world = body.omega_world_rad_s(for_omega);
  out.q_world_body = fusion::normalized_or_identity(fusion::exp_rotation_vector(h * omega_world) * s.q_world_body);
  return out;
}

RigidBodyState rk4(const RigidBody& body, const RigidBodyState& s, std::int64_t t_ns, std::int64_t h_ns,
                   const WrenchFunction& wrench) {
  const double h = static_cast<double>(h_ns) * 1e-9;
  const std::int64_t t_mid = t_ns + h_ns / 2;
  const StateDerivative k1 = body.derivative(s, wrench(t_ns, s));
  const RigidBodyState s2 = add_scaled(s, 0.5 * h, k1);
  const StateDerivative k2 = body.derivative(s2, wrench(t_mid, s2));
  const RigidBodyState s3 = add_scaled(s, 0.5 * h, k2);
  const StateDerivative k3 = body.derivative(s3, wrench(t_mid, s3));
  const RigidBodyState s4 = add_scaled(s, h, k3);
  const StateDerivative k4 = body.derivative(s4, wrench(t_ns + h_ns, s4));
  StateDerivative sum;
  sum.v_world_m_s = k1.v_world_m_s + 2.0 * k2.v_world_m_s + 2.0 * k3.v_world_m_s + k4.v_world_m_s;
  sum.q_dot_coeffs = k1.q_dot_coeffs + 2.0 * k2.q_dot_coeffs + 2.0 * k3.q_dot_coeffs + k4.q_dot_coeffs;
  sum.force_world_N = k1.force_world_N + 2.0 * k2.force_world_N + 2.0 * k3.force_world_N + k4.force_world_N;
  sum.torque_world_N_m =
      k1.torque_world_N_m + 2.0 * k2.torque_world_N_m + 2.0 * k3.torque_world_N_m + k4.torque_world_N_m;
  RigidBodyState out = add_scaled(s, h / 6.0, sum);
  out.q_world_body = fusion::normalized_or_identity(out.q_world_body);
  return out;
}

}  // namespace

std::string_view integrator_name(IntegratorMethod method) {
  switch (method) {
    case IntegratorMethod::explicit_euler: return "explicit-euler";
    case IntegratorMethod::semi_implicit_euler: return "semi-implicit-euler";
    case IntegratorMethod::rk4: return "rk4";
  }
  return "?";
}

std::optional<IntegratorMethod> integrator_from_name(std::string_view name) {
  for (auto m : {IntegratorMethod::explicit_euler, IntegratorMethod::semi_implicit_euler, IntegratorMethod::rk4})
    if (integrator_name(m) == name) return m;
  return std::nullopt;
}

RigidBodyState integrate_step(IntegratorMethod method, const RigidBody& body, const RigidBodyState& s,
                              std::int64_t t_ns, std::int64_t h_ns, const WrenchFunction& wrench) {
  const double h = static_cast<double>(h_ns) * 1e-9;
  switch (method) {
    case IntegratorMethod::explicit_euler: return explicit_euler(body, s, t_ns, h, wrench);
    case IntegratorMethod::semi_implicit_euler: return semi_implicit_euler(body, s, t_ns, h, wrench);
    case IntegratorMethod::rk4: return rk4(body, s, t_ns, h_ns, wrench);
  }
  return s;
}

}  // namespace imud::sim
