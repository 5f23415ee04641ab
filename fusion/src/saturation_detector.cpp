#include "imud/fusion/saturation_detector.hpp"

#include <algorithm>
#include <cmath>

namespace imud::fusion {

SaturationDetector::SaturationDetector(std::optional<double> stated_range, double floor)
    : stated_range_(stated_range), floor_(floor) {}

void SaturationDetector::reset() {
  sides_ = {};
  resolution_ = {};
  has_previous_ = false;
}

double SaturationDetector::count(int axis, double magnitude) const {
  const double cap = kMaxCountFraction * magnitude;
  return resolution_[axis] > 0.0 ? std::min(resolution_[axis], cap) : cap;
}

std::optional<double> SaturationDetector::learnt_rail(int axis, bool positive) const {
  return sides_[axis * 2 + (positive ? 0 : 1)].rail;
}

unsigned SaturationDetector::update(const Vec3& v) {
  unsigned clipped = 0;
  for (int i = 0; i < 3; ++i) {
    const double value = v(i);
    const double magnitude = std::abs(value);
    if (has_previous_) {
      const double step = std::abs(value - previous_(i));
      if (step > 0.0 && (resolution_[i] == 0.0 || step < resolution_[i])) resolution_[i] = step;
    }
    if (stated_range_ && magnitude >= *stated_range_ * (1.0 - kStatedRangeSlack)) clipped |= 1u << i;

    Side& side = sides_[i * 2 + (value < 0.0 ? 1 : 0)];
    Side& other = sides_[i * 2 + (value < 0.0 ? 0 : 1)];
    other.run = 0;
    const double tolerance = count(i, magnitude);
    side.extreme = std::max(side.extreme, magnitude);
    // A rail is never exceeded: a reading beyond it shows that the run was a peak of the motion.
    if (side.rail && magnitude > *side.rail + tolerance) side.rail.reset();
    if (side.rail && magnitude >= *side.rail - tolerance) {
      clipped |= 1u << i;
      continue;
    }
    const bool at_extreme = magnitude >= floor_ && magnitude >= side.extreme - tolerance;
    if (!at_extreme) {
      side.run = 0;
      continue;
    }
    // Pinned: the same level, within half a count (a rail is one value; a noisy peak rarely
    // repeats one level kPinnedReadings times).
    if (side.run > 0 && std::abs(magnitude - side.run_value) <= 0.5 * tolerance) {
      ++side.run;
    } else {
      side.run = 1;
      side.run_value = magnitude;
    }
    if (side.run >= kPinnedReadings) {
      side.rail = std::min(side.run_value, magnitude);
      clipped |= 1u << i;
    }
  }
  previous_ = v;
  has_previous_ = true;
  return clipped;
}

}  // namespace imud::fusion
