#pragma once
// Strapdown integration of q̇ = ½ q ⊗ [0, ω_body] over one sample interval, for body-frame rates.
//
// Three methods, all normalizing q after every step:
//   euler        q + ½ dt q ⊗ [0, ω]: the lecture's explicit Euler; first order (the quiz needs it).
//   exponential  q ⊗ exp(ω dt): exact if ω is constant over the step; first order in general, since
//                one rate stands for the whole step.
//   coning       (default) uses the rates at both ends of the step, ω0 at its start and ω1 at its end,
//                as a linear rate profile: rotation vector φ = ½(ω0 + ω1) dt + (dt²/12) ω0 × ω1 (the
//                trapezoid plus the coning term of the Bortz equation), then q ⊗ exp(φ). Third order
//                locally on smooth motion; errors of order dt² over a fixed time.
// The one-rate methods use the rate of the sample that ends the step (the newest measurement), as
// causal filters do.

#include "imud/fusion/rotation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string_view>

namespace imud::fusion {

enum class IntegratorKind { euler, exponential, coning };

/// "euler", "exponential", "coning"; nullopt for anything else.
std::optional<IntegratorKind> parse_integrator(std::string_view name);
std::string_view integrator_name(IntegratorKind kind);
std::array<std::string_view, 3> integrator_names();

/// exp([0, v/2]) for a rotation vector v (rad), as a unit quaternion. Uses a series with no
/// trigonometry for ‖v‖ < 0.1 rad (exact to double rounding there), sin/cos above. Inline: it is
/// on every filter's per-sample path, where a call costs as much as the series.
inline Quat exp_rotation_vector_fast(const Vec3& v) {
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

/// One step of each method; dt_s ≥ 0. Every result is normalized.
Quat integrate_euler(const Quat& q_world_body, const Vec3& omega_body_rad_s, double dt_s);
Quat integrate_exponential(const Quat& q_world_body, const Vec3& omega_body_rad_s, double dt_s);
Quat integrate_coning(const Quat& q_world_body, const Vec3& omega_start_body_rad_s,
                      const Vec3& omega_end_body_rad_s, double dt_s);

/// The rate a held gyro row (no new reading: a gyro slower than its rows) is predicted with, for
/// interval-mean readings. Each reading ω̄ₖ is the mean over its interval Tₖ and stands for the
/// interval's middle, so two adjacent readings give the line ω(t) through their middles; the
/// published orientation e seconds after the last reading turns by e · ω at the middle of those e
/// seconds: ω̄ₖ + slope · (Tₖ + e)/2. The last reading alone is that rate half an interval and
/// more late, off by the angular acceleration times (Tₖ + e)/2 (simulated swinging wobble at up
/// to 6 rad/s, gyro at 50 Hz in 100 Hz rows: 6D inclination 0.146° → 0.128°, against 0.121° with
/// the gyro on every row). The filter's own state stays at the last reading: only the prediction
/// uses the line.
struct HeldRateLine {
  Vec3 slope_rad_s2 = Vec3::Zero();  // between the last two readings' middles
  double last_reading_dt_s = 0.0;    // the last reading's interval Tₖ (0: none that a line can start from)
  bool has_slope = false;

  void reset() { *this = HeldRateLine{}; }
  /// A new reading ω̄ₖ over dt_s, after `previous` ω̄ₖ₋₁ (nullptr: none, or across a gap); a long
  /// step (rows lost) is not adjacent to the reading before it, and starts no line.
  void new_reading(const Vec3& omega_rad_s, const Vec3* previous_rad_s, double dt_s, bool long_step) {
    has_slope = previous_rad_s && dt_s > 0.0 && last_reading_dt_s > 0.0 && !long_step;
    if (has_slope) slope_rad_s2 = (omega_rad_s - *previous_rad_s) / (0.5 * (dt_s + last_reading_dt_s));
    last_reading_dt_s = long_step ? 0.0 : dt_s;
  }
  /// The rotation vector [rad] over the elapsed_s since the last reading, whose rate (as the filter
  /// now corrects it) is omega_rad_s. The line reaches one of the last reading's intervals ahead,
  /// no further: a slower sensor's next reading is due by then, and beyond it the reading's own
  /// rate is held. Readings that repeat for longer (a gyro reading exactly zero at rest, a stuck
  /// one) are no slope to follow: extrapolated over a 0.25 s hold, the slope of a motion's last two
  /// readings turned the orientation of a body at rest.
  Vec3 rotation_rad(const Vec3& omega_rad_s, double elapsed_s) const {
    if (!has_slope) return elapsed_s * omega_rad_s;
    const double along_line_s = std::min(elapsed_s, last_reading_dt_s);
    return elapsed_s * omega_rad_s + (along_line_s * 0.5 * (last_reading_dt_s + along_line_s)) * slope_rad_s2;
  }
};

/// q turned by the rotation over a long step of dt_s (rows lost: more than a few of the stream's
/// intervals, less than a gap), from the interval-mean reading before it, omega_before (with its
/// line, `before`: the slope from the reading before that) to the one after it, omega_after, the
/// mean over its own interval reading_dt_s at the step's end. With a slope the rate is the
/// parabola that leaves the reading before with that slope and meets the reading after, both at
/// their intervals' middles, integrated in pieces of at most reading_dt_s (the axis turns over
/// the step). Without one, the mean of the two readings over the whole step. On the simulated
/// swinging wobble (up to 6 rad/s) with 0.10–0.19 s of rows lost every 5 s: 9D 2.48° → 0.58°,
/// 6D 2.16° → 0.39° (the mean's error over 0.15 s is ω'' T³ / 12, degrees at the wobble's
/// 1 Hz; the parabola's is a power of T smaller). The result is unit. With `laid`, the parabola
/// is kept there (open) for close_lost_rows_bridge at the next reading.
/// A bridge over lost rows that bridge_lost_rows laid with the parabola, kept open until the next
/// new reading gives the rate's slope at the step's end too. Then the cubic through the rates and
/// slopes at both ends (Hermite) replaces the parabola (close_lost_rows_bridge): rows lost on the
/// simulated swinging wobble, 9D 0.58° → 0.47°, 6D 0.39° → 0.23°.
struct LostRowsBridge {
  bool open = false;
  Vec3 omega_before_rad_s = Vec3::Zero();   // the reading before the step, at τ = 0
  Vec3 slope_before_rad_s2 = Vec3::Zero();  // the rate's slope there
  Vec3 omega_after_rad_s = Vec3::Zero();    // the reading after, at τ = end_s
  Vec3 laid_rad = Vec3::Zero();             // the parabola's rotation over the step (sum of its pieces)
  double start_s = 0.0;                     // τ of the step's start (half the reading before's interval)
  double dt_s = 0.0;                        // the step
  double end_s = 0.0;                       // τ of the reading after's middle
  double after_dt_s = 0.0;                  // the reading after's interval
};

Quat bridge_lost_rows(const Quat& q, const Vec3& omega_before_rad_s, const HeldRateLine& before,
                      const Vec3& omega_after_rad_s, double dt_s, double reading_dt_s, LostRowsBridge* laid = nullptr);

/// The next new reading after an open bridge (omega_next over next_dt_s, not itself a long step):
/// q, the orientation after that reading's own step (step_rotation_rad, the rotation vector it
/// turned by), with the Hermite's difference from the parabola added where the bridge ended. The
/// bridge is closed.
Quat close_lost_rows_bridge(LostRowsBridge& bridge, const Quat& q, const Vec3& step_rotation_rad,
                            const Vec3& omega_next_rad_s, double next_dt_s);

/// A chosen method with the one piece of history the coning method needs (the previous rate).
class Integrator {
 public:
  explicit Integrator(IntegratorKind kind = IntegratorKind::coning) : kind_(kind) {}

  IntegratorKind kind() const { return kind_; }
  /// Advances q by dt_s with the rate measured at the end of the step. Without a previous rate (the
  /// first step, or after reset()) the coning method falls back to the exponential map.
  Quat step(const Quat& q_world_body, const Vec3& omega_body_rad_s, double dt_s);
  /// Remembers a rate without integrating (the first sample, or the sample after a gap).
  void set_previous_rate(const Vec3& omega_body_rad_s) {
    remember(omega_body_rad_s);
    has_previous_rate_ = true;
  }
  /// Forgets the previous rate (across a gap it no longer describes the step's start).
  void reset() { has_previous_rate_ = false; }
  /// The one piece of history (for saving and restoring a filter's state): the rate the next
  /// coning step starts from, if any.
  std::optional<Vec3> previous_rate() const {
    if (!has_previous_rate_) return std::nullopt;
    return Vec3(previous_omega_body_rad_s_.x(), previous_omega_body_rad_s_.y(), previous_omega_body_rad_s_.z());
  }
  void set_previous_rate(const std::optional<Vec3>& omega_body_rad_s) {
    if (omega_body_rad_s) set_previous_rate(*omega_body_rad_s);
    else reset();
  }

 private:
  IntegratorKind kind_;
  void remember(const Vec3& omega_body_rad_s) {
    previous_omega_body_rad_s_ = Vec4(omega_body_rad_s.x(), omega_body_rad_s.y(), omega_body_rad_s.z(), 0.0);
  }

  // The previous rate padded to four aligned doubles: written as two 16-byte halves and read back
  // the same way. A Vec3 was written as 16 + 8 bytes and read as 8 + 16, a load that spans two
  // stores, which the CPU cannot forward from its store buffer: that stall alone made the coning
  // step twice as slow as the exponential one. A flag beside it rather than std::optional, so
  // nothing is constructed or destroyed on a step.
  using Vec4 = Eigen::Matrix<double, 4, 1>;
  Vec4 previous_omega_body_rad_s_ = Vec4::Zero();
  bool has_previous_rate_ = false;
};

}  // namespace imud::fusion
