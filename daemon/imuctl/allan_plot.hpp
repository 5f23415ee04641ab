#pragma once
// The Allan deviation curves as an SVG file: log-log axes, one line per axis, its confidence
// bounds as a band of vertical strokes.
#include "imud/calib/allan_deviation.hpp"

#include <string>
#include <vector>

namespace imud::imuctl {

struct AllanCurve {
  std::string label;
  std::vector<calib::AllanPoint> points;
};

/// One SVG document with the curves of one sensor (same units), titled `title`.
std::string allan_svg(const std::string& title, const std::string& unit, const std::vector<AllanCurve>& curves);

}  // namespace imud::imuctl
