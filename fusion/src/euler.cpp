#include "imud/fusion/euler.hpp"

#include <cctype>
#include <cmath>
#include <numbers>

namespace imud::fusion {

namespace {

constexpr std::array<char, 3> kAxisNames{'X', 'Y', 'Z'};

// Levi-Civita sign of (i, j, k) for distinct axes: +1 for xyz, yzx, zxy, −1 otherwise.
int permutation_sign(int i, int j, int k) { return (i - j) * (j - k) * (k - i) / 2; }

double quat_component(const Quat& q, int axis) { return q.vec()[axis]; }

// Extrinsic sequence (i, j, k) → angles (θ1, θ2, θ3), q = q_k(θ3) q_j(θ2) q_i(θ1), by the direct
// method of Bernardes and Viollet ("Quaternion to Euler angles conversion: a direct, general and
// computationally efficient method", PLoS ONE 17(11), 2022). Tait-Bryan sequences are reduced to
// proper Euler ones by a fixed 45° re-parametrisation of the quaternion components, which is why
// θ2 is shifted by π/2 at the end. Returns the generic (non-singular) solution only.
std::array<double, 3> extrinsic_from_quat(int i, int j, int k_in, const Quat& q, double* middle) {
  const bool proper = (i == k_in);
  const int k = proper ? 3 - i - j : k_in;
  const int sign = permutation_sign(i, j, k);
  const double qw = q.w();
  const double qi = quat_component(q, i);
  const double qj = quat_component(q, j);
  const double qk = quat_component(q, k) * sign;

  double a, b, c, d;
  if (proper) {
    a = qw;
    b = qi;
    c = qj;
    d = qk;
  } else {
    a = qw - qj;
    b = qi + qk;
    c = qj + qw;
    d = qk - qi;
  }
  double theta2 = 2.0 * std::atan2(std::hypot(c, d), std::hypot(a, b));
  const double half_sum = std::atan2(b, a);
  const double half_diff = std::atan2(d, c);
  double theta1 = half_sum - half_diff;
  double theta3 = half_sum + half_diff;
  if (!proper) {
    theta3 *= sign;
    theta2 -= std::numbers::pi / 2.0;
  }
  *middle = theta2;
  return {theta1, theta2, theta3};
}

}  // namespace

std::string EulerSequence::name() const {
  std::string s{kAxisNames[axes[0]], kAxisNames[axes[1]], kAxisNames[axes[2]]};
  s += frame == EulerFrame::intrinsic ? " intrinsic" : " extrinsic";
  return s;
}

std::optional<EulerSequence> parse_euler_sequence(std::string_view text) {
  EulerSequence seq;
  std::string_view letters = text.substr(0, 3);
  std::string_view suffix = text.size() > 3 ? text.substr(3) : std::string_view{};
  if (letters.size() != 3) return std::nullopt;
  for (int n = 0; n < 3; ++n) {
    const char upper = static_cast<char>(std::toupper(static_cast<unsigned char>(letters[n])));
    if (upper < 'X' || upper > 'Z') return std::nullopt;
    seq.axes[n] = upper - 'X';
  }
  if (seq.axes[0] == seq.axes[1] || seq.axes[1] == seq.axes[2]) return std::nullopt;
  if (suffix.empty() || suffix == "-intrinsic" || suffix == " intrinsic") {
    seq.frame = EulerFrame::intrinsic;
  } else if (suffix == "-extrinsic" || suffix == " extrinsic") {
    seq.frame = EulerFrame::extrinsic;
  } else {
    return std::nullopt;
  }
  return seq;
}

std::array<EulerSequence, 12> all_euler_sequences(EulerFrame frame) {
  std::array<EulerSequence, 12> out;
  int n = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        if (i != j && j != k) out[n++] = EulerSequence{{i, j, k}, frame};
  return out;
}

Quat elementary_rotation(int axis, double angle_rad) {
  const double h = 0.5 * angle_rad;
  Quat q(std::cos(h), 0.0, 0.0, 0.0);
  q.vec()[axis] = std::sin(h);
  return q;
}

Quat quat_from_euler(const EulerSequence& seq, const std::array<double, 3>& a) {
  const Quat q1 = elementary_rotation(seq.axes[0], a[0]);
  const Quat q2 = elementary_rotation(seq.axes[1], a[1]);
  const Quat q3 = elementary_rotation(seq.axes[2], a[2]);
  return seq.frame == EulerFrame::intrinsic ? Quat(q1 * q2 * q3) : Quat(q3 * q2 * q1);
}

EulerAngles euler_from_quat(const EulerSequence& seq, const Quat& q_in) {
  const Quat q = q_in.normalized();
  const auto [A, B, C] = seq.axes;
  EulerAngles out;
  double middle = 0.0;
  // Intrinsic "ABC" (a1, a2, a3) is extrinsic "CBA" (a3, a2, a1).
  if (seq.frame == EulerFrame::extrinsic) {
    out.angles_rad = extrinsic_from_quat(A, B, C, q, &middle);
  } else {
    const auto rev = extrinsic_from_quat(C, B, A, q, &middle);
    out.angles_rad = {rev[2], rev[1], rev[0]};
  }

  const double singular_distance =
      seq.is_proper_euler()
          ? std::min(std::abs(middle), std::abs(middle - std::numbers::pi))
          : std::abs(std::abs(middle) - std::numbers::pi / 2.0);
  if (singular_distance < kGimbalLockTolerance) {
    // a3 := 0; then q = q_A(a1) q_B(a2) (intrinsic) or q = q_B(a2) q_A(a1) (extrinsic), so the
    // rotation left after removing a2 is purely about A and a1 is its angle.
    out.gimbal_lock = true;
    out.angles_rad[2] = 0.0;
    const Quat q_mid_inv = elementary_rotation(B, -middle);
    const Quat q_first = seq.frame == EulerFrame::intrinsic ? Quat(q * q_mid_inv) : Quat(q_mid_inv * q);
    out.angles_rad[0] = 2.0 * std::atan2(quat_component(q_first, A), q_first.w());
  }
  out.angles_rad[0] = wrap_pi(out.angles_rad[0]);
  out.angles_rad[2] = wrap_pi(out.angles_rad[2]);
  return out;
}

}  // namespace imud::fusion
