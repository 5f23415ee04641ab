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
// 1/‖q‖ for ‖q‖² = n2 of a quaternion that should be unit. A product of unit quaternions is unit to a
// few ulp, so n2 = 1 + e with tiny e, and 1/√(1 + e) = 1 − e/2 + 3e²/8 − …: for |e| < 1e-8 the first
// two terms are exact to below 4e-17, without a square root and a division.
inline double inverse_norm_of_near_unit(double n2) {
  const double excess = n2 - 1.0;
  if (std::abs(excess) < 1e-8) return 1.0 - 0.5 * excess;
  return 1.0 / std::sqrt(n2);
}

// ‖q‖², summed as a tree so its latency is one multiply and two adds.
inline double squared_norm(const Quat& q) {
  return (q.w() * q.w() + q.x() * q.x()) + (q.y() * q.y() + q.z() * q.z());
}

// q ⊗ dq for a unit dq, scaled to unit length. Quaternion norms multiply, ‖q ⊗ dq‖ = ‖q‖ ‖dq‖, so the
// scale is worked out from q alone, beside the product instead of after it: the step's critical path
// (the chain from one q to the next) is one product and one multiply. Each step thus removes the norm
// error its input carries, and what it adds itself is rounding, removed by the next step. A q with no
// finite unit length (never produced here) is returned unchanged.
inline Quat unit_product(const Quat& q, const Quat& dq_unit) {
  const double n2 = squared_norm(q);
  if (!(n2 > 0.0) || !std::isfinite(n2) || !dq_unit.coeffs().allFinite()) return q;
  const double scale = inverse_norm_of_near_unit(n2);
  const Quat p = q * dq_unit;
  return Quat(p.w() * scale, p.x() * scale, p.y() * scale, p.z() * scale);
}
}  // namespace

Quat integrate_euler(const Quat& q, const Vec3& w, double dt_s) {
  // q ⊗ [0, ω] written out, so no temporary quaternion product is needed.
  const double h = 0.5 * dt_s;
  const Quat qdot_h(-q.x() * w.x() - q.y() * w.y() - q.z() * w.z(),
                    q.w() * w.x() + q.y() * w.z() - q.z() * w.y(),
                    q.w() * w.y() - q.x() * w.z() + q.z() * w.x(),
                    q.w() * w.z() + q.x() * w.y() - q.y() * w.x());
  // q ⊗ [0, ω] is orthogonal to q, so ‖q + h q ⊗ [0, ω]‖² = ‖q‖² (1 + h²‖ω‖²): the scale to unit
  // length is 1/‖q‖ (from q alone) times 1/√(1 + h²‖ω‖²) (from ω alone), neither waiting for the sum.
  const double n2 = squared_norm(q);
  if (!(n2 > 0.0) || !std::isfinite(n2)) return q;
  const double growth = 1.0 / std::sqrt(1.0 + h * h * w.squaredNorm());
  if (!(growth > 0.0)) return q;  // h²‖ω‖² overflowed: no step is meaningful
  const double scale = inverse_norm_of_near_unit(n2) * growth;
  const double hs = h * scale;
  return Quat(scale * q.w() + hs * qdot_h.w(), scale * q.x() + hs * qdot_h.x(),
              scale * q.y() + hs * qdot_h.y(), scale * q.z() + hs * qdot_h.z());
}

Quat integrate_exponential(const Quat& q, const Vec3& w, double dt_s) {
  return unit_product(q, exp_rotation_vector_fast(w * dt_s));
}

Quat bridge_lost_rows(const Quat& q, const Vec3& omega_before_rad_s, const HeldRateLine& before,
                      const Vec3& omega_after_rad_s, double dt_s, double reading_dt_s, LostRowsBridge* laid) {
  if (laid) laid->open = false;
  if (!(dt_s > 0.0)) return q;
  if (!before.has_slope || !(reading_dt_s > 0.0) || !(reading_dt_s < dt_s))
    return (q * exp_rotation_vector((0.5 * dt_s) * (omega_before_rad_s + omega_after_rad_s))).normalized();
  // Time τ from the middle of the reading before: the step is [a, a + dt], the reading after
  // stands for τ = end = a + dt − reading_dt / 2; ω(τ) = ω_before + slope τ + c τ², ω(end) = ω_after.
  const double a = 0.5 * before.last_reading_dt_s;
  const double end = a + dt_s - 0.5 * reading_dt_s;
  const Vec3& slope = before.slope_rad_s2;
  const Vec3 c = (omega_after_rad_s - omega_before_rad_s - end * slope) / (end * end);
  const int pieces = static_cast<int>(std::ceil(dt_s / reading_dt_s - 1e-9));
  Quat out = q;
  Vec3 sum = Vec3::Zero();
  double t0 = a;
  for (int i = 1; i <= pieces; ++i) {
    const double t1 = a + dt_s * i / pieces;
    const Vec3 rotation = (t1 - t0) * omega_before_rad_s + (0.5 * (t1 * t1 - t0 * t0)) * slope +
                          ((t1 * t1 * t1 - t0 * t0 * t0) / 3.0) * c;
    out = out * exp_rotation_vector(rotation);
    sum += rotation;
    t0 = t1;
  }
  if (laid) {
    *laid = LostRowsBridge{true, omega_before_rad_s, slope, omega_after_rad_s, sum, a, dt_s, end, reading_dt_s};
  }
  return out.normalized();
}

Quat close_lost_rows_bridge(LostRowsBridge& bridge, const Quat& q, const Vec3& step_rotation_rad,
                            const Vec3& omega_next_rad_s, double next_dt_s) {
  if (!bridge.open) return q;
  bridge.open = false;
  if (!(next_dt_s > 0.0)) return q;
  // The slope at the reading after: from it to this one, middle to middle.
  const Vec3 slope_after = (omega_next_rad_s - bridge.omega_after_rad_s) / (0.5 * (bridge.after_dt_s + next_dt_s));
  // The Hermite cubic on u = τ / end ∈ [0, 1] and its basis' integrals: ∫h00 = u − u³ + u⁴/2,
  // ∫h10 = u²/2 − 2u³/3 + u⁴/4, ∫h01 = u³ − u⁴/2, ∫h11 = −u³/3 + u⁴/4 (the step runs half an
  // interval past the reading after's middle, to u slightly above 1).
  const double l = bridge.end_s;
  const auto integrals = [](double u) {
    const double u2 = u * u, u3 = u2 * u, u4 = u3 * u;
    return Eigen::Vector4d(u - u3 + 0.5 * u4, 0.5 * u2 - 2.0 / 3.0 * u3 + 0.25 * u4, u3 - 0.5 * u4, -u3 / 3.0 + 0.25 * u4);
  };
  const Eigen::Vector4d w = l * (integrals((bridge.start_s + bridge.dt_s) / l) - integrals(bridge.start_s / l));
  const Vec3 hermite_rad = w(0) * bridge.omega_before_rad_s + (w(1) * l) * bridge.slope_before_rad_s2 +
                           w(2) * bridge.omega_after_rad_s + (w(3) * l) * slope_after;
  // The difference belongs where the bridge ended, before this reading's step: moved through it.
  const Vec3 difference_rad = hermite_rad - bridge.laid_rad;
  const Quat step = exp_rotation_vector(step_rotation_rad);
  return (q * exp_rotation_vector(step.conjugate() * difference_rad)).normalized();
}

namespace {
inline Quat coning_step(const Quat& q, const Vec3& w0, const Vec3& w1, double dt_s) {
  const Vec3 phi = (0.5 * dt_s) * (w0 + w1) + (dt_s * dt_s * (1.0 / 12.0)) * w0.cross(w1);
  return unit_product(q, exp_rotation_vector_fast(phi));
}
}  // namespace

Quat integrate_coning(const Quat& q, const Vec3& w0, const Vec3& w1, double dt_s) {
  return coning_step(q, w0, w1, dt_s);
}

Quat Integrator::step(const Quat& q, const Vec3& w, double dt_s) {
  Quat out;
  switch (kind_) {
    case IntegratorKind::euler: out = integrate_euler(q, w, dt_s); break;
    case IntegratorKind::exponential: out = integrate_exponential(q, w, dt_s); break;
    case IntegratorKind::coning:
      // Without a previous rate, ω0 = ω1: φ = ω dt, the exponential step, with no branch.
      out = coning_step(q, has_previous_rate_ ? Vec3(previous_omega_body_rad_s_.head<3>()) : w, w, dt_s);
      break;
  }
  remember(w);
  has_previous_rate_ = true;
  return out;
}

}  // namespace imud::fusion
