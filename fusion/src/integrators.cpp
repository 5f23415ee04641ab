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

namespace {
// The body of exp_rotation_vector_fast, inlined into the integrators (a call there costs as much
// as the series).
inline Quat exp_small_step(const Vec3& v) {
  const double theta2 = v.squaredNorm();
  double c;  // cos(θ/2)
  double s;  // sin(θ/2) / θ
  if (theta2 < 1e-2) {
    // h = θ/2 < 0.05: Taylor series of cos h and sin(h)/(2h) up to h⁸; the first term left out is
    // below h¹⁰/10! ≈ 3e-20, under double rounding. The coefficients are multiplied, not divided:
    // a chain of divisions would dominate the step's latency.
    constexpr double c2 = -1.0 / 2.0, c4 = 1.0 / 24.0, c6 = -1.0 / 720.0, c8 = 1.0 / 40320.0;
    constexpr double s2 = -1.0 / 6.0, s4 = 1.0 / 120.0, s6 = -1.0 / 5040.0, s8 = 1.0 / 362880.0;
    const double h2 = 0.25 * theta2;
    c = 1.0 + h2 * (c2 + h2 * (c4 + h2 * (c6 + h2 * c8)));
    s = 0.5 * (1.0 + h2 * (s2 + h2 * (s4 + h2 * (s6 + h2 * s8))));
  } else {
    const double theta = std::sqrt(theta2);
    c = std::cos(0.5 * theta);
    s = std::sin(0.5 * theta) / theta;
  }
  return Quat(c, s * v.x(), s * v.y(), s * v.z());
}
}  // namespace

Quat exp_rotation_vector_fast(const Vec3& v) { return exp_small_step(v); }

namespace {
// Scales q to unit length; a step that would leave no finite unit quaternion (a finite but absurd
// rate) keeps the start. A product of unit quaternions is unit to a few ulp, so ‖q‖² = 1 + e with
// tiny e, and 1/√(1 + e) = 1 − e/2 + 3e²/8 − …: for |e| < 1e-8 the first two terms are exact to
// below 4e-17, without the square root and division on the step's critical path.
Quat normalized_step(const Quat& q, const Quat& start) {
  const double n2 = q.coeffs().squaredNorm();
  const double excess = n2 - 1.0;
  double inv;
  if (std::abs(excess) < 1e-8) {
    inv = 1.0 - 0.5 * excess;
  } else {
    if (!(n2 > 0.0) || !std::isfinite(n2)) return start;
    inv = 1.0 / std::sqrt(n2);
  }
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
  // q ⊗ [0, ω] is orthogonal to q, so ‖q + h q ⊗ [0, ω]‖² = ‖q‖² (1 + h²‖ω‖²). Dividing by the second
  // factor uses only ω (it does not wait for q); normalized_step then removes what is left of ‖q‖.
  const double growth = 1.0 / std::sqrt(1.0 + h * h * w.squaredNorm());
  const double hg = h * growth;
  return normalized_step(Quat(growth * q.w() + hg * qdot_h.w(), growth * q.x() + hg * qdot_h.x(),
                              growth * q.y() + hg * qdot_h.y(), growth * q.z() + hg * qdot_h.z()),
                         q);
}

Quat integrate_exponential(const Quat& q, const Vec3& w, double dt_s) {
  return normalized_step(q * exp_small_step(w * dt_s), q);
}

Quat integrate_coning(const Quat& q, const Vec3& w0, const Vec3& w1, double dt_s) {
  const Vec3 phi = (0.5 * dt_s) * (w0 + w1) + (dt_s * dt_s * (1.0 / 12.0)) * w0.cross(w1);
  return normalized_step(q * exp_small_step(phi), q);
}

Quat Integrator::step(const Quat& q, const Vec3& w, double dt_s) {
  Quat out;
  switch (kind_) {
    case IntegratorKind::euler: out = integrate_euler(q, w, dt_s); break;
    case IntegratorKind::exponential: out = integrate_exponential(q, w, dt_s); break;
    case IntegratorKind::coning:
      out = has_previous_rate_ ? integrate_coning(q, previous_omega_body_rad_s_, w, dt_s)
                               : integrate_exponential(q, w, dt_s);
      break;
  }
  previous_omega_body_rad_s_ = w;
  has_previous_rate_ = true;
  return out;
}

}  // namespace imud::fusion
