#pragma once
// Euler and fixed angles in all 12 axis sequences, intrinsic (moving axes) and extrinsic (fixed axes).
//
// Definitions (angles a1, a2, a3 listed in the order of the sequence's letters):
//   intrinsic "ABC": rotate about A by a1, then about the moved B by a2, then the moved C by a3:
//                    R = R_A(a1) R_B(a2) R_C(a3)
//   extrinsic "ABC": rotate about the fixed A by a1, then fixed B by a2, then fixed C by a3:
//                    R = R_C(a3) R_B(a2) R_A(a1)
// So intrinsic "ZYX" (yaw, pitch, roll) is aerospace's heading-pitch-bank, and equals extrinsic
// "XYZ" with the angles reversed: the lecture's R^F_x R^F_y R^F_z = R^E_z R^E_y R^E_x.
//
// Ranges: a1, a3 in (-π, π]; a2 in [-π/2, π/2] for Tait-Bryan sequences (three different axes) and
// in [0, π] for proper Euler sequences (first axis repeated).
//
// Gimbal lock: when a2 is within kGimbalLockTolerance of its singular value (±π/2 for Tait-Bryan,
// 0 or π for proper Euler) only a1 ± a3 is determined. The rule: a3 is set to 0 and a1 carries the
// whole rotation about the locked axis; the result says gimbal_lock = true. For "ZYX" that keeps the
// heading and zeroes the roll, as aircraft displays do.

#include "imud/fusion/rotation.hpp"

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace imud::fusion {

enum class EulerFrame { intrinsic, extrinsic };

struct EulerSequence {
  std::array<int, 3> axes{2, 1, 0};  // 0 = x, 1 = y, 2 = z; consecutive axes differ
  EulerFrame frame = EulerFrame::intrinsic;

  bool is_proper_euler() const { return axes[0] == axes[2]; }
  /// e.g. "ZYX intrinsic"
  std::string name() const;
};

/// Parses "ZYX", "zyx", "XYX", …, with an optional frame suffix: "ZYX", "ZYX-intrinsic",
/// "XYZ-extrinsic". Without a suffix the sequence is intrinsic. nullopt for anything else.
std::optional<EulerSequence> parse_euler_sequence(std::string_view text);

/// All 12 sequences in one frame (for tests and for UIs that list them).
std::array<EulerSequence, 12> all_euler_sequences(EulerFrame frame);

struct EulerAngles {
  std::array<double, 3> angles_rad{};  // a1, a2, a3 in the sequence's order
  bool gimbal_lock = false;
};

/// |a2 − singular value| below this (rad) counts as gimbal lock: the first and third axes are then
/// within ~1e-7 rad of parallel, where a1 and a3 are no longer separately observable in doubles.
inline constexpr double kGimbalLockTolerance = 1e-7;

Quat quat_from_euler(const EulerSequence& seq, const std::array<double, 3>& angles_rad);
EulerAngles euler_from_quat(const EulerSequence& seq, const Quat& q);

/// Elementary rotation about axis 0, 1 or 2.
Quat elementary_rotation(int axis, double angle_rad);

}  // namespace imud::fusion
