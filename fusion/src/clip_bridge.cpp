#include "imud/fusion/clip_bridge.hpp"

#include <algorithm>
#include <cmath>

namespace imud::fusion {

void ClipBridge::reset() {
  s_ = ClipBridgeState{};
}

Vec3 ClipBridge::predicted_missed_rad() const {
  Vec3 out = Vec3::Zero();
  for (int i = 0; i < 3; ++i) {
    const Axis& a = s_.axes[i];
    if (a.phase == Phase::free || !(a.entry_slope > 0.0) || !(a.peak_curvature > 0.0)) continue;
    const double c = a.peak_curvature;
    const double variance = a.peak_curvature2 - c * c;
    if (a.peaks < kMinPeaksToPredict || variance > kCurvatureSpread * kCurvatureSpread * c * c) continue;
    const double peak_s = 2.0 * a.entry_slope / c;  // where the parabola is back at the rail
    const double tau = std::clamp(s_.t_s - a.t_enter, 0.0, peak_s);
    const double side = a.rail < 0.0 ? -1.0 : 1.0;
    const double area_rad = tau * tau * (0.5 * a.entry_slope - c * tau / 6.0);
    out(i) = side * std::min(area_rad, kMaxAreaFactor * a.peak_area_rad);
  }
  return out;
}

bool ClipBridge::active() const {
  for (const Axis& a : s_.axes)
    if (a.phase != Phase::free) return true;
  return false;
}

ClipBridgeUpdate ClipBridge::update(const Vec3& omega, double dt_s, unsigned clipped_axes, const Quat& q_before,
                                    const Quat& q_after) {
  const double t_before_s = s_.t_s;
  s_.t_s += dt_s;
  // The path starts at the reading before the first clipped one: a clip's entry crossing lies
  // between the two.
  if (s_.path.empty() && clipped_axes != 0 && !active()) s_.path.push_back({t_before_s, q_before, Vec3::Zero()});
  if (!s_.path.empty() && !s_.path_overflowed) {
    if (s_.path.size() < kMaxClipSteps) s_.path.push_back({s_.t_s, q_after, Vec3::Zero()});
    else s_.path_overflowed = true;
  }
  const bool path_whole = !s_.path.empty() && !s_.path_overflowed;
  ClipBridgeUpdate out;
  Vec3 at_once_rad = Vec3::Zero();  // what closed here, where the path was not kept whole
  for (int i = 0; i < 3; ++i) {
    const AxisClose closed = axis_update(i, omega(i), (clipped_axes >> i) & 1u);
    out.missed_rad(i) = closed.area_rad;
    at_once_rad(i) = closed.area_rad - closed.guess_rad;
  }
  // Laid along the path when it was kept whole (lay() rewrote its end); else at once, here.
  Quat q = path_whole ? s_.path.back().q_inertial_body : q_after;
  if (!path_whole && !at_once_rad.isZero()) q = q * exp_rotation_vector(at_once_rad);
  // What the guess of the clips still open adds over this reading (none open: nothing to do, the
  // common case on every reading).
  Vec3 guess_rad = Vec3::Zero();
  const Vec3 predicted_rad = active() ? predicted_missed_rad() : Vec3::Zero();
  for (int i = 0; i < 3 && active(); ++i) {
    if (s_.axes[i].phase == Phase::free) continue;
    guess_rad(i) = predicted_rad(i) - s_.axes[i].guessed_rad;
    s_.axes[i].guessed_rad = predicted_rad(i);
  }
  if (!guess_rad.isZero()) q = (q * exp_rotation_vector(guess_rad)).normalized();
  if (path_whole) {
    s_.path.back().q_inertial_body = q;
    s_.path.back().guess_rad = guess_rad;
  }
  out.q_inertial_body = q;
  if (!s_.path.empty() && !active()) {
    s_.path.clear();  // keeps its capacity: the next clip does not allocate
    s_.path_overflowed = false;
  }
  return out;
}

void ClipBridge::lay(int axis, double s, double t_enter, double t_exit, double entry_slope, double exit_slope) {
  if (s_.path_overflowed || s_.path.size() < 2) return;
  // ∫ from t_enter of T (m0 h10(u) + m1 h11(u)) dt, u = (t − t_enter) / T, with the Hermite bases
  // h10 = u³ − 2u² + u and h11 = u³ − u²: T² (m0 (u⁴/4 − 2u³/3 + u²/2) + m1 (u⁴/4 − u³/3)).
  const double span_s = t_exit - t_enter;
  const auto area_to = [&](double t) {
    if (!(span_s > 0.0)) return 0.0;  // no peak: only the guess is taken back
    const double u = std::clamp((t - t_enter) / span_s, 0.0, 1.0);
    const double u2 = u * u, u3 = u2 * u, u4 = u3 * u;
    return span_s * span_s *
           (entry_slope * (0.25 * u4 - 2.0 / 3.0 * u3 + 0.5 * u2) + exit_slope * (0.25 * u4 - u3 / 3.0));
  };
  Quat q_previous_old = s_.path.front().q_inertial_body;  // the path as it was, step by step
  Quat q_new = q_previous_old;
  double area_before = area_to(s_.path.front().t_s);
  for (std::size_t k = 1; k < s_.path.size(); ++k) {
    ClipStep& step = s_.path[k];
    const Quat q_step = q_previous_old.conjugate() * step.q_inertial_body;  // this reading's own rotation
    q_previous_old = step.q_inertial_body;
    const double area = area_to(step.t_s);
    Vec3 excess_rad = Vec3::Zero();
    excess_rad(axis) = s * (area - area_before) - step.guess_rad(axis);  // the step carried its guess
    step.guess_rad(axis) = 0.0;
    area_before = area;
    q_new = q_new * q_step;
    if (excess_rad(axis) != 0.0) q_new = q_new * exp_rotation_vector(excess_rad);
    q_new.normalize();
    step.q_inertial_body = q_new;
  }
}

ClipBridge::AxisClose ClipBridge::axis_update(int axis, double v, bool clipped) {
  Axis& a = s_.axes[axis];
  const double t = s_.t_s;
  const auto remember = [&a](double value, double time) {
    a.v2 = a.v1;
    a.t2 = a.t1;
    a.v1 = value;
    a.t1 = time;
    a.history = std::min(a.history + 1, 2);
  };
  switch (a.phase) {
    case Phase::free: {
      if (!clipped) {
        remember(v, t);
        return {};
      }
      // Entering: seen from the rail's side (s = ±1), the readings before rise toward it.
      a.rail = v;
      a.phase = Phase::clipped;
      a.t_last_clipped = t;
      const double s = v < 0.0 ? -1.0 : 1.0;
      a.entry_slope = 0.0;
      a.t_enter = a.history > 0 ? a.t1 : t;
      if (a.history == 2 && a.t1 > a.t2) {
        a.entry_slope = s * (a.v1 - a.v2) / (a.t1 - a.t2);
        if (a.entry_slope > 0.0)
          a.t_enter = std::clamp(a.t1 + s * (a.rail - a.v1) / a.entry_slope, a.t1, t);
      }
      return {};
    }
    case Phase::clipped:
      if (clipped) {
        a.t_last_clipped = t;
      } else {
        a.phase = Phase::exiting;
        a.history = 0;
        remember(v, t);
      }
      return {};
    case Phase::exiting: {
      if (clipped) {  // back on the rail after one reading: the same clip goes on
        a.phase = Phase::clipped;
        a.t_last_clipped = t;
        return {};
      }
      remember(v, t);
      a.phase = Phase::free;
      const double s = a.rail < 0.0 ? -1.0 : 1.0;
      const double exit_slope = a.t1 > a.t2 ? s * (a.v1 - a.v2) / (a.t1 - a.t2) : 0.0;  // < 0 for a peak
      const double t_exit =
          exit_slope < 0.0 ? std::clamp(a.t2 + s * (a.rail - a.v2) / exit_slope, a.t_last_clipped, a.t2) : 0.0;
      const double span_s = t_exit - a.t_enter;
      AxisClose closed;
      closed.guess_rad = a.guessed_rad;
      a.guessed_rad = 0.0;
      if (!(a.entry_slope > 0.0) || !(exit_slope < 0.0) || !(span_s > 0.0)) {  // no peak: the guess is taken back
        if (closed.guess_rad != 0.0) lay(axis, s, 0.0, 0.0, 0.0, 0.0);
        return closed;
      }
      lay(axis, s, a.t_enter, t_exit, a.entry_slope, exit_slope);
      const double area_rad = span_s * span_s * (a.entry_slope - exit_slope) / 12.0;
      a.peaks = std::min(a.peaks + 1, kCurvatureMemory);
      const double curvature = (a.entry_slope - exit_slope) / span_s;
      a.peak_curvature += (curvature - a.peak_curvature) / a.peaks;
      a.peak_curvature2 += (curvature * curvature - a.peak_curvature2) / a.peaks;
      a.peak_area_rad += (area_rad - a.peak_area_rad) / a.peaks;
      closed.area_rad = s * area_rad;
      return closed;
    }
  }
  return {};
}

}  // namespace imud::fusion
