#pragma once
// Axis remap for the mounting of a sensor: which sensor axis, with which sign, becomes each body axis.
//
// Text form: three comma-separated signed axis letters giving the body x, y and z axes in sensor
// axes. "x,-z,y" means body_x = sensor_x, body_y = −sensor_z, body_z = sensor_y. Spaces are allowed,
// "+" is optional, case is ignored; "identity" (or "x,y,z") is the default. Only the 24 proper
// rotations are accepted (each axis once, determinant +1): a mirror would flip the sign of the
// gyro's rotation sense, which no mounting can do. The same remap applies to gyro, accelerometer and
// magnetometer, so it is q_body_sensor and rotates every vector the same way.

#include "imud/fusion/rotation.hpp"

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace imud::fusion {

class AxisRemap {
 public:
  /// Identity.
  AxisRemap() = default;

  /// nullopt for malformed text, a repeated axis or a mirror (determinant −1).
  static std::optional<AxisRemap> parse(std::string_view text);
  /// All 24 proper remaps (for tests and UIs), identity first.
  static std::array<AxisRemap, 24> all();

  /// v_body from v_sensor.
  Vec3 apply(const Vec3& v_sensor) const {
    return {sign_[0] * v_sensor[axis_[0]], sign_[1] * v_sensor[axis_[1]],
            sign_[2] * v_sensor[axis_[2]]};
  }
  bool is_identity() const { return axis_ == std::array<int, 3>{0, 1, 2} && sign_ == std::array<double, 3>{1, 1, 1}; }
  /// R_body_sensor as a matrix (a signed permutation).
  Mat3 matrix() const;
  /// Text form that parse() reads back, e.g. "x,-z,y".
  std::string text() const;

 private:
  std::array<int, 3> axis_{0, 1, 2};       // sensor axis feeding body axis k
  std::array<double, 3> sign_{1.0, 1.0, 1.0};
};

}  // namespace imud::fusion
