#pragma once
// Time steppers for the rigid-body state. All normalize the quaternion after the step.
//
// explicit-euler       Y_{n+1} = Y_n + h Ẏ(t_n, Y_n), exactly as the lecture defines it (the quiz
//                      depends on that): every part of Y, including q, advances with the derivative
//                      at the current state. First order; q leaves the unit sphere until normalized.
// semi-implicit-euler  momenta first, P_{n+1} = P_n + h F(t_n, Y_n), L_{n+1} = L_n + h τ(t_n, Y_n);
//                      then x_{n+1} = x_n + h P_{n+1}/m and q_{n+1} = exp(h ω_{n+1}) ⊗ q_n with
//                      ω_{n+1} = R_n I_body⁻¹ R_nᵀ L_{n+1}. The exponential map (rather than
//                      q + h q̇) keeps q on the unit sphere and is exact for a constant world rate.
// rk4                  classic fourth-order Runge-Kutta on (x, q, P, L), forces evaluated at
//                      t, t + h/2, t + h/2, t + h. The default.

#include "imud/sim/rigid_body.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <string_view>

namespace imud::sim {

enum class IntegratorMethod { explicit_euler, semi_implicit_euler, rk4 };

/// "explicit-euler", "semi-implicit-euler", "rk4".
std::string_view integrator_name(IntegratorMethod method);
std::optional<IntegratorMethod> integrator_from_name(std::string_view name);

/// Net wrench on the body at time t (ns) in state s. Time is integer nanoseconds so that a force's
/// window [start, start + duration) is decided exactly, not by floating-point rounding.
using WrenchFunction = std::function<Wrench(std::int64_t t_ns, const RigidBodyState& s)>;

/// Advances `s` from t_ns by h_ns (> 0).
RigidBodyState integrate_step(IntegratorMethod method, const RigidBody& body, const RigidBodyState& s,
                              std::int64_t t_ns, std::int64_t h_ns, const WrenchFunction& wrench);

}  // namespace imud::sim
