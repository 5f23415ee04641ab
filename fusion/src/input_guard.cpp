#include "imud/fusion/input_guard.hpp"

#include <cmath>

namespace imud::fusion {

namespace {
bool saturated(const Eigen::Vector3d& v, const std::optional<double>& range) {
  return range && v.cwiseAbs().maxCoeff() >= *range;
}
bool implausible(const Eigen::Vector3d& v, double limit) { return v.cwiseAbs().maxCoeff() > limit; }
}  // namespace

InputGuard::InputGuard(const InputGuardParams& params)
    : params_(params), gap_threshold_ns_(std::llround(params.gap_threshold_s * 1e9)) {}

GuardVerdict InputGuard::check(const ImuSample& s, TrackerCounters& counters) {
  GuardVerdict v;
  if (!s.gyro_rad_s.allFinite()) {
    ++counters.dropped_nonfinite_gyro;
    return v;
  }
  if (implausible(s.gyro_rad_s, kImplausibleGyroRadS)) {
    ++counters.dropped_implausible_gyro;
    return v;
  }
  if (last_timestamp_ns_) {
    if (s.timestamp_ns == *last_timestamp_ns_) {
      ++counters.dropped_duplicate_time;
      return v;
    }
    if (s.timestamp_ns < *last_timestamp_ns_) {
      ++counters.dropped_backward_time;
      return v;
    }
    const std::int64_t step_ns = s.timestamp_ns - *last_timestamp_ns_;
    if (step_ns > gap_threshold_ns_) {
      v.gap = true;
      ++counters.gaps;
    } else {
      v.dt_s = static_cast<double>(step_ns) * 1e-9;
    }
  } else {
    v.first = true;
  }
  v.accepted = true;
  last_timestamp_ns_ = s.timestamp_ns;

  v.gyro_saturated = saturated(s.gyro_rad_s, params_.gyro_range_rad_s);
  if (v.gyro_saturated) {
    ++counters.gyro_saturated;
    v.any_saturated = true;
  }
  if (s.accel_m_s2) {
    if (!s.accel_m_s2->allFinite()) {
      ++counters.accel_nonfinite;
    } else if (implausible(*s.accel_m_s2, kImplausibleAccelMS2)) {
      ++counters.accel_implausible;
    } else if (saturated(*s.accel_m_s2, params_.accel_range_m_s2)) {
      ++counters.accel_saturated;
      v.any_saturated = true;
    } else {
      v.accel_usable = true;
    }
  }
  if (s.mag_uT) {
    if (!s.mag_uT->allFinite()) {
      ++counters.mag_nonfinite;
    } else if (implausible(*s.mag_uT, kImplausibleMagUT)) {
      ++counters.mag_implausible;
    } else if (saturated(*s.mag_uT, params_.mag_range_uT)) {
      ++counters.mag_saturated;
      v.any_saturated = true;
    } else {
      v.mag_usable = true;
    }
  }
  return v;
}

}  // namespace imud::fusion
