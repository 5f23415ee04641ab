#include "imud/fusion/euler.hpp"

#include "rotation_test_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace imud::fusion {
namespace {

using testing::matrix_near;
using testing::same_rotation;
constexpr double pi = std::numbers::pi;

// Elementary rotation matrices as the lecture prints them (those three are right), written out here
// so the conversions are checked against an independent product rather than against themselves.
Mat3 elementary_matrix(int axis, double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 m;
  if (axis == 0) m << 1, 0, 0, 0, c, -s, 0, s, c;
  if (axis == 1) m << c, 0, s, 0, 1, 0, -s, 0, c;
  if (axis == 2) m << c, -s, 0, s, c, 0, 0, 0, 1;
  return m;
}

Mat3 product_of_elementary(const EulerSequence& seq, const std::array<double, 3>& a) {
  const Mat3 r1 = elementary_matrix(seq.axes[0], a[0]);
  const Mat3 r2 = elementary_matrix(seq.axes[1], a[1]);
  const Mat3 r3 = elementary_matrix(seq.axes[2], a[2]);
  return seq.frame == EulerFrame::intrinsic ? Mat3(r1 * r2 * r3) : Mat3(r3 * r2 * r1);
}

std::vector<EulerSequence> all_24() {
  std::vector<EulerSequence> out;
  for (auto frame : {EulerFrame::intrinsic, EulerFrame::extrinsic})
    for (const auto& s : all_euler_sequences(frame)) out.push_back(s);
  return out;
}

// Angle triples inside the canonical ranges and away from gimbal lock.
std::vector<std::array<double, 3>> regular_angles(const EulerSequence& seq) {
  std::vector<std::array<double, 3>> out;
  const std::vector<double> outer = {-3.0, -1.7, -0.4, 0.0, 0.3, 1.2, 2.9, pi};
  const std::vector<double> middle = seq.is_proper_euler()
                                         ? std::vector<double>{1e-3, 0.4, 1.5, 2.5, pi - 1e-3}
                                         : std::vector<double>{-pi / 2 + 1e-3, -1.0, 0.0, 0.7, pi / 2 - 1e-3};
  for (double a : outer)
    for (double b : middle)
      for (double c : outer) out.push_back({a, b, c});
  return out;
}

TEST(Euler, TwelveDistinctSequencesPerFrame) {
  const auto seqs = all_euler_sequences(EulerFrame::intrinsic);
  int proper = 0;
  for (const auto& s : seqs) proper += s.is_proper_euler() ? 1 : 0;
  EXPECT_EQ(proper, 6);
  EXPECT_EQ(seqs[0].name(), "XYX intrinsic");
}

TEST(Euler, EverySequenceMatchesTheProductOfElementaryRotations) {
  for (const auto& seq : all_24()) {
    for (const auto& a : regular_angles(seq)) {
      EXPECT_TRUE(matrix_near(to_matrix(quat_from_euler(seq, a)), product_of_elementary(seq, a), 1e-14))
          << seq.name();
    }
  }
}

TEST(Euler, EverySequenceRoundTripsInsideItsRanges) {
  for (const auto& seq : all_24()) {
    for (const auto& a : regular_angles(seq)) {
      const EulerAngles back = euler_from_quat(seq, quat_from_euler(seq, a));
      EXPECT_FALSE(back.gimbal_lock) << seq.name();
      for (int k = 0; k < 3; ++k) {
        // a1 = a3 = π may come back as π (the range is half-open at −π).
        EXPECT_NEAR(std::remainder(back.angles_rad[k] - a[k], 2 * pi), 0.0, 1e-9)
            << seq.name() << " angle " << k << " of (" << a[0] << ", " << a[1] << ", " << a[2] << ")";
      }
    }
  }
}

TEST(Euler, RandomRotationsReconstructInEverySequence) {
  for (const auto& seq : all_24()) {
    for (const Quat& q : testing::random_quaternions(200, 3)) {
      const EulerAngles e = euler_from_quat(seq, q);
      const double a2 = e.angles_rad[1];
      if (seq.is_proper_euler()) {
        EXPECT_GE(a2, 0.0);
        EXPECT_LE(a2, pi);
      } else {
        EXPECT_GE(a2, -pi / 2);
        EXPECT_LE(a2, pi / 2);
      }
      for (int k : {0, 2}) {
        EXPECT_GT(e.angles_rad[k], -pi);
        EXPECT_LE(e.angles_rad[k], pi);
      }
      EXPECT_TRUE(same_rotation(quat_from_euler(seq, e.angles_rad), q, 1e-12)) << seq.name();
    }
  }
}

TEST(Euler, GimbalLockIsDetectedAndResolvedByZeroingTheThirdAngle) {
  for (const auto& seq : all_24()) {
    const std::vector<double> singular =
        seq.is_proper_euler() ? std::vector<double>{0.0, pi} : std::vector<double>{pi / 2, -pi / 2};
    for (double b : singular) {
      for (double a : {-2.0, 0.0, 0.4, 3.0}) {
        for (double c : {-1.0, 0.0, 0.9}) {
          const Quat q = quat_from_euler(seq, {a, b, c});
          const EulerAngles e = euler_from_quat(seq, q);
          EXPECT_TRUE(e.gimbal_lock) << seq.name() << " b=" << b;
          EXPECT_EQ(e.angles_rad[2], 0.0) << seq.name();
          EXPECT_NEAR(std::abs(e.angles_rad[1]), std::abs(b), 1e-7) << seq.name();
          // The rotation itself is preserved: only the split between a1 and a3 is chosen.
          EXPECT_TRUE(same_rotation(quat_from_euler(seq, e.angles_rad), q, 1e-7)) << seq.name();
        }
      }
    }
  }
}

TEST(Euler, NearGimbalLockStillSeparatesTheAngles) {
  const auto seq = *parse_euler_sequence("ZYX");
  const std::array<double, 3> a{0.5, pi / 2 - 1e-5, -0.3};
  const EulerAngles e = euler_from_quat(seq, quat_from_euler(seq, a));
  EXPECT_FALSE(e.gimbal_lock);
  EXPECT_TRUE(same_rotation(quat_from_euler(seq, e.angles_rad), quat_from_euler(seq, a), 1e-12));
  EXPECT_NEAR(e.angles_rad[1], a[1], 1e-9);
}

TEST(Euler, YawPitchRollKnownValues) {
  const auto zyx = *parse_euler_sequence("ZYX");
  // A pure 90° turn about z (left turn in ENU) is yaw +90°.
  const EulerAngles e = euler_from_quat(zyx, from_axis_angle(Vec3::UnitZ(), pi / 2));
  EXPECT_NEAR(e.angles_rad[0], pi / 2, 1e-15);
  EXPECT_NEAR(e.angles_rad[1], 0.0, 1e-15);
  EXPECT_NEAR(e.angles_rad[2], 0.0, 1e-15);
  // A right-handed rotation of 0.5 rad about +y is a2 = +0.5 in ZYX (the sign follows the axis, not
  // a nose-up convention; the gpsd pitch is derived from it at the protocol edge).
  const EulerAngles p = euler_from_quat(zyx, from_axis_angle(Vec3::UnitY(), 0.5));
  EXPECT_NEAR(p.angles_rad[1], 0.5, 1e-15);
}

TEST(Euler, FixedAxesEqualMovingAxesInReverse) {
  // The lecture: R^F_x(30) R^F_y(60) R^F_z(90) = R^E_z(90) R^E_y(60) R^E_x(30), i.e. extrinsic XYZ with
  // (30, 60, 90) is intrinsic ZYX with (90, 60, 30).
  const double d = pi / 180;
  const Quat fixed = quat_from_euler(*parse_euler_sequence("XYZ-extrinsic"), {30 * d, 60 * d, 90 * d});
  const Quat moving = quat_from_euler(*parse_euler_sequence("ZYX-intrinsic"), {90 * d, 60 * d, 30 * d});
  EXPECT_TRUE(same_rotation(fixed, moving, 1e-15));
}

TEST(Euler, ParsesSequences) {
  EXPECT_EQ(parse_euler_sequence("zyx")->axes, (std::array<int, 3>{2, 1, 0}));
  EXPECT_EQ(parse_euler_sequence("XYZ-extrinsic")->frame, EulerFrame::extrinsic);
  EXPECT_EQ(parse_euler_sequence("ZXZ")->frame, EulerFrame::intrinsic);
  EXPECT_FALSE(parse_euler_sequence("XXY"));
  EXPECT_FALSE(parse_euler_sequence("XY"));
  EXPECT_FALSE(parse_euler_sequence("XYW"));
  EXPECT_FALSE(parse_euler_sequence("XYZ-sideways"));
}

}  // namespace
}  // namespace imud::fusion
