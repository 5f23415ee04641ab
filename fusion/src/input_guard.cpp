#include "imud/fusion/input_guard.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace imud::fusion {

namespace {
constexpr std::int64_t kInt64Max = std::numeric_limits<std::int64_t>::max();
constexpr std::int64_t kMinGapNs = static_cast<std::int64_t>(kMinGap_s * 1e9);
constexpr std::int64_t kFirstStepGapNs = static_cast<std::int64_t>(kFirstStepGap_s * 1e9);

bool implausible(const Eigen::Vector3d& v, double limit) { return v.cwiseAbs().maxCoeff() > limit; }
}  // namespace

std::optional<std::string> gap_threshold_error(double gap_threshold_s) {
  if (gap_threshold_s > 0.0 && gap_threshold_s <= kMaxGapThreshold_s) return std::nullopt;
  std::ostringstream text;
  text << gap_threshold_s << " is outside (0, " << kMaxGapThreshold_s << "] s";
  return text.str();
}

void NominalInterval::add_step(std::int64_t step_ns) {
  steps_ns_[next_] = step_ns;
  next_ = (next_ + 1) % kWindow;
  if (count_ < kWindow) ++count_;
  // While the window fills, every step (the threshold is needed from the second sample on); then
  // once per window: the nominal rate of a stream changes rarely, if ever.
  if (count_ < kWindow || ++since_median_ >= kWindow) {
    since_median_ = 0;
    std::int64_t sorted[kWindow];
    std::copy(steps_ns_, steps_ns_ + count_, sorted);
    std::nth_element(sorted, sorted + count_ / 2, sorted + count_);
    median_ns_ = sorted[count_ / 2];
  }
}

InputGuard::InputGuard(const InputGuardParams& params)
    : params_(params),
      gyro_clip_(params.gyro_range_rad_s, kGyroRailFloor_rad_s),
      accel_clip_(params.accel_range_m_s2, kAccelRailFloor_m_s2),
      mag_clip_(params.mag_range_uT, kMagRailFloor_uT) {
  if (params.gap_threshold_s) {
    if (const auto error = gap_threshold_error(*params.gap_threshold_s))
      throw std::invalid_argument("gap_threshold_s: " + *error);
    fixed_gap_threshold_ns_ = std::llround(*params.gap_threshold_s * 1e9);  // ≤ 3.6e12: no overflow
  }
}

std::int64_t InputGuard::gap_threshold_ns() const {
  if (fixed_gap_threshold_ns_) return *fixed_gap_threshold_ns_;
  const auto nominal_ns = nominal_.interval_ns();
  if (!nominal_ns) return kFirstStepGapNs;
  // Saturating: a stream whose steps are already absurd (a clock in the far future) has no gaps.
  const std::int64_t intervals_ns = *nominal_ns > kInt64Max / kGapIntervals ? kInt64Max : *nominal_ns * kGapIntervals;
  return std::max(kMinGapNs, intervals_ns);
}

bool InputGuard::repeats(const Eigen::Vector3d& reading, std::int64_t timestamp_ns, LastReading& previous) {
  constexpr auto kMaxHoldNs = static_cast<std::int64_t>(kMaxHold_s * 1e9);
  // The streams' clocks can be anywhere in int64 (the guard sees them before any time check): an
  // interval that does not fit is not a short hold.
  std::int64_t since_ns = 0;
  const bool recent = previous.value && !__builtin_sub_overflow(timestamp_ns, previous.timestamp_ns, &since_ns) &&
                      since_ns < kMaxHoldNs;
  const bool repeat = recent && *previous.value == reading;
  if (previous.value) {
    // A running mean over the first kRepeatWindow rows, then an exponential one over that many:
    // past the start the weight is the power of two 1/kRepeatWindow, a multiplication as exact as
    // the division (which every reading of every sensor would otherwise wait for).
    static_assert((kRepeatWindow & (kRepeatWindow - 1)) == 0, "a power of two: x / w == x * (1 / w)");
    constexpr double kSteadyWeight = 1.0 / kRepeatWindow;
    const double change = (repeat ? 1.0 : 0.0) - previous.repeat_fraction;
    if (previous.rows < kRepeatWindow) {
      previous.repeat_fraction += change / ++previous.rows;
    } else {
      previous.repeat_fraction += change * kSteadyWeight;
    }
  }
  if (!repeat) {
    previous.value = reading;
    previous.timestamp_ns = timestamp_ns;
  }
  return repeat;
}

bool InputGuard::held(const Eigen::Vector3d& reading, std::int64_t timestamp_ns, LastReading& previous) {
  return repeats(reading, timestamp_ns, previous) && previous.repeat_fraction >= kSlowSensorRepeatFraction;
}

InputGuard::Admission InputGuard::admission(const ImuSample& s, std::optional<std::int64_t> last_timestamp_ns) {
  if (!s.gyro_rad_s.allFinite()) return Admission::kNonfiniteGyro;
  if (implausible(s.gyro_rad_s, kImplausibleGyroRadS)) return Admission::kImplausibleGyro;
  if (last_timestamp_ns && s.timestamp_ns == *last_timestamp_ns) return Admission::kDuplicateTime;
  if (last_timestamp_ns && s.timestamp_ns < *last_timestamp_ns) return Admission::kBackwardTime;
  return Admission::kAccepted;
}

GuardVerdict InputGuard::check(const ImuSample& s, TrackerCounters& counters) {
  GuardVerdict v;
  switch (admission(s, last_timestamp_ns_)) {
    case Admission::kAccepted: break;
    case Admission::kNonfiniteGyro: ++counters.dropped_nonfinite_gyro; return v;
    case Admission::kImplausibleGyro: ++counters.dropped_implausible_gyro; return v;
    case Admission::kDuplicateTime: ++counters.dropped_duplicate_time; return v;
    case Admission::kBackwardTime: ++counters.dropped_backward_time; return v;
  }
  if (last_timestamp_ns_) {
    std::int64_t step_ns = 0;
    if (__builtin_sub_overflow(s.timestamp_ns, *last_timestamp_ns_, &step_ns)) step_ns = kInt64Max;
    if (step_ns > gap_threshold_ns()) {
      v.gap = true;
      ++counters.gaps;
    } else {
      v.dt_s = static_cast<double>(step_ns) * 1e-9;
      v.reading_dt_s = v.dt_s;
      const auto nominal_ns = nominal_.interval_ns();
      if (nominal_ns && *nominal_ns > 0 && *nominal_ns <= kInt64Max / kGapIntervals &&
          step_ns > *nominal_ns * kGapIntervals) {
        v.long_step = true;
        v.reading_dt_s = static_cast<double>(*nominal_ns) * 1e-9;
        ++counters.long_steps;
      }
    }
    nominal_.add_step(step_ns);
  } else {
    v.first = true;
  }
  v.accepted = true;
  last_timestamp_ns_ = s.timestamp_ns;

  v.gyro_held = repeats(s.gyro_rad_s, s.timestamp_ns, previous_gyro_);
  if (v.gyro_held) ++counters.gyro_held;
  else gyro_clipped_axes_ = gyro_clip_.update(s.gyro_rad_s);
  v.gyro_clipped_axes = gyro_clipped_axes_;
  v.gyro_saturated = gyro_clipped_axes_ != 0;
  if (v.gyro_saturated) {
    ++counters.gyro_saturated;
    v.any_saturated = true;
  }
  if (s.accel_m_s2) {
    if (!s.accel_m_s2->allFinite()) {
      ++counters.accel_nonfinite;
    } else if (implausible(*s.accel_m_s2, kImplausibleAccelMS2)) {
      ++counters.accel_implausible;
    } else if (held(*s.accel_m_s2, s.timestamp_ns, previous_accel_)) {
      v.accel_held = true;
      ++counters.accel_held;
    } else if (accel_clip_.update(*s.accel_m_s2) != 0) {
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
    } else if (held(*s.mag_uT, s.timestamp_ns, previous_mag_)) {
      v.mag_held = true;
      ++counters.mag_held;
    } else if (mag_clip_.update(*s.mag_uT) != 0) {
      ++counters.mag_saturated;
      v.any_saturated = true;
    } else {
      v.mag_usable = true;
    }
  }
  return v;
}

}  // namespace imud::fusion
