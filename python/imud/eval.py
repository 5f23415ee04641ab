"""BROAD's error metrics (Laidig et al., Data 2021; fusion/metrics.hpp), as `imuctl eval` computes
them: error quaternion in the world frame e = q_est ⊗ q_truth⁻¹,
  total       2 acos |e_w|
  heading     2 atan |e_z / e_w|     (about the world vertical)
  inclination 2 acos √(e_w² + e_z²)  (tilt)
"""

from . import _imud


def orientation_errors(q_est, q_truth):
    """Per-sample errors [rad] of q_est against q_truth ((4,) or (N, 4) each, [w, x, y, z]; need
    not be unit or share a sign): a dict of total_rad, heading_rad, inclination_rad."""
    return _imud.orientation_errors(q_est, q_truth)


def compare(estimate_timestamps_ns, estimate_quat, truth_timestamps_ns, truth_quat, ranges=None,
            tolerance_ms=1.0):
    """RMSEs [deg] of an estimated trajectory against a reference: each estimate row is matched to
    the nearest truth row within tolerance_ms and scored when inside `ranges` ((K, 2) inclusive
    [start_ns, end_ns], e.g. imud.read_ranges(movement.csv); None: every row). nan rows are
    skipped. Returns a dict: total_rmse_deg, heading_rmse_deg, inclination_rmse_deg, matched,
    outside_ranges, no_truth_row, truth_missing, estimate_missing (imuctl eval's numbers)."""
    return _imud.compare(estimate_timestamps_ns, estimate_quat, truth_timestamps_ns, truth_quat, ranges,
                         tolerance_ms)
