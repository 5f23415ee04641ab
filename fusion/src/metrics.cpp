#include "imud/fusion/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace imud::fusion {

OrientationError orientation_error(const Quat& q_est, const Quat& q_truth) {
  const Quat e = q_est.normalized() * q_truth.normalized().conjugate();
  const double aw = std::abs(e.w());
  const double az = std::abs(e.z());
  OrientationError out;
  out.total_rad = 2.0 * std::acos(std::min(1.0, aw));
  out.heading_rad = 2.0 * std::atan2(az, aw);
  out.inclination_rad = 2.0 * std::acos(std::min(1.0, std::sqrt(aw * aw + az * az)));
  return out;
}

namespace {
bool inside(std::span<const TimeRange> ranges, std::int64_t t) {
  if (ranges.empty()) return true;
  return std::any_of(ranges.begin(), ranges.end(),
                     [t](const TimeRange& r) { return t >= r.start_ns && t <= r.end_ns; });
}
}  // namespace

TrajectoryErrors compare_trajectories(std::span<const StampedOrientation> estimate,
                                      std::span<const StampedOrientation> truth,
                                      std::span<const TimeRange> ranges, std::int64_t tolerance_ns) {
  TrajectoryErrors out;
  double sum_total = 0.0, sum_heading = 0.0, sum_inclination = 0.0;
  std::size_t j = 0;  // first truth row not before the current estimate time - tolerance
  for (const StampedOrientation& est : estimate) {
    while (j < truth.size() && truth[j].timestamp_ns < est.timestamp_ns - tolerance_ns) ++j;
    // Nearest among the rows within the tolerance.
    std::size_t best = truth.size();
    std::int64_t best_dt = tolerance_ns + 1;
    for (std::size_t k = j; k < truth.size() && truth[k].timestamp_ns <= est.timestamp_ns + tolerance_ns;
         ++k) {
      const std::int64_t dt = std::abs(truth[k].timestamp_ns - est.timestamp_ns);
      if (dt < best_dt) {
        best_dt = dt;
        best = k;
      }
    }
    if (best == truth.size()) {
      ++out.no_truth_row;
      continue;
    }
    if (!inside(ranges, est.timestamp_ns)) {
      ++out.outside_ranges;
      continue;
    }
    if (!truth[best].q_world_body.coeffs().allFinite()) {
      ++out.truth_missing;
      continue;
    }
    if (!est.q_world_body.coeffs().allFinite()) {
      ++out.estimate_missing;
      continue;
    }
    const OrientationError e = orientation_error(est.q_world_body, truth[best].q_world_body);
    sum_total += e.total_rad * e.total_rad;
    sum_heading += e.heading_rad * e.heading_rad;
    sum_inclination += e.inclination_rad * e.inclination_rad;
    ++out.matched;
  }
  if (out.matched > 0) {
    const double n = static_cast<double>(out.matched);
    const double to_deg = 180.0 / std::numbers::pi;
    out.total_rmse_deg = std::sqrt(sum_total / n) * to_deg;
    out.heading_rmse_deg = std::sqrt(sum_heading / n) * to_deg;
    out.inclination_rmse_deg = std::sqrt(sum_inclination / n) * to_deg;
  }
  return out;
}

}  // namespace imud::fusion
