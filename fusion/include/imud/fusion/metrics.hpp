#pragma once
// Orientation error metrics as BROAD defines them (github.com/dlaidig/broad, example_code/
// broad_utils.py): error quaternion in the world frame e = q_est ⊗ q_truth⁻¹,
//   total       2 acos |e_w|
//   heading     2 atan |e_z / e_w|        (the rotation about world vertical)
//   inclination 2 acos √(e_w² + e_z²)     (what is left: tilt)
// RMSE over the samples inside the movement ranges; samples without a reference are skipped.

#include "imud/fusion/rotation.hpp"

#include <cstddef>
#include <cstdint>
#include <span>

namespace imud::fusion {

struct OrientationError {
  double total_rad = 0.0;
  double heading_rad = 0.0;
  double inclination_rad = 0.0;
};

/// q's need not be unit or share a sign; both are normalized first.
OrientationError orientation_error(const Quat& q_est_world_body, const Quat& q_truth_world_body);

struct StampedOrientation {
  std::int64_t timestamp_ns = 0;
  Quat q_world_body = Quat::Identity();  // non-finite: no value at this time
};

/// Inclusive range [start_ns, end_ns].
struct TimeRange {
  std::int64_t start_ns = 0;
  std::int64_t end_ns = 0;
};

struct TrajectoryErrors {
  double total_rmse_deg = 0.0;
  double heading_rmse_deg = 0.0;
  double inclination_rmse_deg = 0.0;
  std::size_t matched = 0;           // estimate rows scored
  std::size_t outside_ranges = 0;    // matched in time but outside the movement ranges
  std::size_t no_truth_row = 0;      // no truth row within the tolerance
  std::size_t truth_missing = 0;     // truth row is nan (markers lost)
  std::size_t estimate_missing = 0;  // estimate row is nan
};

/// Matches each estimate row to the nearest truth row in time (within tolerance_ns) and accumulates
/// RMSEs over the rows inside `ranges` (all rows when `ranges` is empty). Both sequences must be
/// sorted by time.
TrajectoryErrors compare_trajectories(std::span<const StampedOrientation> estimate,
                                      std::span<const StampedOrientation> truth,
                                      std::span<const TimeRange> ranges, std::int64_t tolerance_ns);

}  // namespace imud::fusion
