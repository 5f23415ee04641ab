#include "imud/fusion/swing_twist.hpp"

#include <algorithm>
#include <cmath>

namespace imud::fusion {

SwingTwist swing_twist(const Quat& q_in, const Vec3& axis_in) {
  const Vec3 axis = axis_in.normalized();
  const Quat q = canonical(q_in.normalized());
  SwingTwist out;
  const double along = q.vec().dot(axis);
  const Quat twist_raw(q.w(), along * axis.x(), along * axis.y(), along * axis.z());
  const double twist_norm = twist_raw.norm();
  // twist_norm = |cos(swing/2)|: zero only for a swing of exactly π.
  if (twist_norm > 1e-12) {
    out.twist = Quat(twist_raw.coeffs() / twist_norm);
  }
  out.swing = q * out.twist.conjugate();
  out.swing_angle_rad = 2.0 * std::atan2(out.swing.vec().norm(), std::abs(out.swing.w()));
  out.twist_angle_rad = wrap_pi(2.0 * std::atan2(out.twist.vec().dot(axis), out.twist.w()));
  return out;
}

bool within_limits(const Quat& q, const JointLimits& limits) {
  const SwingTwist st = swing_twist(q, limits.axis);
  return st.swing_angle_rad <= limits.cone_half_angle_rad &&
         st.twist_angle_rad >= limits.twist_min_rad && st.twist_angle_rad <= limits.twist_max_rad;
}

Quat clamp_to_limits(const Quat& q, const JointLimits& limits) {
  const Vec3 axis = limits.axis.normalized();
  const SwingTwist st = swing_twist(q, axis);
  Quat swing = st.swing;
  if (st.swing_angle_rad > limits.cone_half_angle_rad) {
    Vec3 swing_vec = log_rotation_vector(st.swing);
    if (swing_vec.norm() < 1e-12) {
      // A swing of exactly π has an undefined direction in log; any perpendicular axis is as near.
      swing_vec = axis.unitOrthogonal() * st.swing_angle_rad;
    }
    swing = exp_rotation_vector(swing_vec.normalized() * limits.cone_half_angle_rad);
  }
  const double twist = std::clamp(st.twist_angle_rad, limits.twist_min_rad, limits.twist_max_rad);
  return swing * from_axis_angle(axis, twist);
}

}  // namespace imud::fusion
