#include "imud/fusion/integrators.hpp"

#include <cmath>

namespace imud::fusion {

std::optional<IntegratorKind> parse_integrator(std::string_view name) {
  if (name == "euler") return IntegratorKind::euler;
  if (name == "exponential") return IntegratorKind::exponential;
  if (name == "coning") return IntegratorKind::coning;
  return std::nullopt;
}

std::string_view integrator_name(IntegratorKind kind) {
  switch (kind) {
    case IntegratorKind::euler: return "euler";
    case IntegratorKind::exponential: return "exponential";
    case IntegratorKind::coning: return "coning";
  }
  return "coning";
}

std::array<std::string_view, 3> integrator_names() { return {"euler", "exponential", "coning"}; }

Quat exp_rotation_vector_fast(const Vec3& v) {
  const double theta2 = v.squaredNorm();
  double c;  // cos(θ/2)
  double s;  // sin(θ/2) / θ
  if (theta2 < 1e-2) {
    // h = θ/2 < 0.05: the next terms are below h^10/10! ≈ 3e-20, under double rounding.
    const double h2 = 0.25 * theta2;
    c = 1.0 - h2 / 2.0 * (1.0 - h2 / 12.0 * (1.0 - h2 / 30.0 * (1.0 - h2 / 56.0)));
    s = 0.5 * (1.0 - h2 / 6.0 * (1.0 - h2 / 20.0 * (1.0 - h2 / 42.0 * (1.0 - h2 / 72.0))));
  } else {
    const double theta = std::sqrt(theta2);
    c = std::cos(0.5 * theta);
    s = std::sin(0.5 * theta) / theta;
  }
  return Quat(c, s * v.x(), s * v.y(), s * v.z());
}

namespace {
// A step that would leave no finite unit quaternion (a finite but absurd rate) keeps the start.
Quat normalized_step(const Quat& q, const Quat& start) {
  const double n2 = q.coeffs().squaredNorm();
  if (!(n2 > 0.0) || !std::isfinite(n2)) return start;
  const double inv = 1.0 / std::sqrt(n2);
  return Quat(q.w() * inv, q.x() * inv, q.y() * inv, q.z() * inv);
}
}  // namespace

Quat integrate_euler(const Quat& q, const Vec3& w, double dt_s) {
  // q ⊗ [0, ω] written out, so no temporary quaternion product is needed.
  const double h = 0.5 * dt_s;
  const Quat qdot_h(-q.x() * w.x() - q.y() * w.y() - q.z() * w.z(),
                    q.w() * w.x() + q.y() * w.z() - q.z() * w.y(),
                    q.w() * w.y() - q.x() * w.z() + q.z() * w.x(),
                    q.w() * w.z() + q.x() * w.y() - q.y() * w.x());
  return normalized_step(Quat(q.w() + h * qdot_h.w(), q.x() + h * qdot_h.x(), q.y() + h * qdot_h.y(),
                              q.z() + h * qdot_h.z()),
                         q);
}

Quat integrate_exponential(const Quat& q, const Vec3& w, double dt_s) {
  return normalized_step(q * exp_rotation_vector_fast(w * dt_s), q);
}

Quat integrate_coning(const Quat& q, const Vec3& w0, const Vec3& w1, double dt_s) {
  const Vec3 phi = 0.5 * dt_s * (w0 + w1) + (dt_s * dt_s / 12.0) * w0.cross(w1);
  return normalized_step(q * exp_rotation_vector_fast(phi), q);
}

Quat Integrator::step(const Quat& q, const Vec3& w, double dt_s) {
  Quat out;
  switch (kind_) {
    case IntegratorKind::euler: out = integrate_euler(q, w, dt_s); break;
    case IntegratorKind::exponential: out = integrate_exponential(q, w, dt_s); break;
    case IntegratorKind::coning:
      out = previous_omega_body_rad_s_ ? integrate_coning(q, *previous_omega_body_rad_s_, w, dt_s)
                                       : integrate_exponential(q, w, dt_s);
      break;
  }
  previous_omega_body_rad_s_ = w;
  return out;
}

}  // namespace imud::fusion
