#pragma once
// Degrees per radian, for the files of this library that give an angle in the degrees a person
// reads (a heading, an uncertainty).

#include <numbers>

namespace imud::fusion::detail {

inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

}  // namespace imud::fusion::detail
