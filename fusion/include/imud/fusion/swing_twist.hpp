#pragma once
// Swing-twist decomposition and the lecture's joint limits (a cone for the swing, a range for the
// twist), on quaternions.

#include "imud/fusion/rotation.hpp"

namespace imud::fusion {

/// q = swing * twist, where twist is a rotation about `axis` (expressed in q's child frame) and
/// swing is a rotation about an axis perpendicular to it. When q turns `axis` by exactly π about a
/// perpendicular axis the twist is undefined; it is then reported as identity.
struct SwingTwist {
  Quat swing = Quat::Identity();
  Quat twist = Quat::Identity();
  double swing_angle_rad = 0.0;  // in [0, π]: how far `axis` is tilted (the lecture's cone angle)
  double twist_angle_rad = 0.0;  // in (-π, π], right-handed about `axis`
};

SwingTwist swing_twist(const Quat& q, const Vec3& axis);

struct JointLimits {
  Vec3 axis = Vec3::UnitX();          // the joint's twist axis, unit, in the child frame
  double cone_half_angle_rad = 0.0;   // maximum swing, in [0, π]
  double twist_min_rad = 0.0;         // twist range, min <= max, within [-π, π]
  double twist_max_rad = 0.0;
};

/// True when q's swing is inside the cone and its twist inside the range. Evaluated with the
/// lecture's closed forms for the x axis generalised to any axis: (1 − cos θ)/2 = |swing vec|² and
/// tan(φ/2) = twist component / w.
bool within_limits(const Quat& q, const JointLimits& limits);

/// The rotation inside the limits closest in swing and twist separately: the swing is shortened
/// along its own great circle to the cone and the twist clamped to the range.
Quat clamp_to_limits(const Quat& q, const JointLimits& limits);

}  // namespace imud::fusion
