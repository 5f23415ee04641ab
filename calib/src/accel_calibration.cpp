#include "imud/calib/accel_calibration.hpp"

#include "imud/calib/norm_fit.hpp"

#include <cmath>

namespace imud::calib {
namespace {

struct Period {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t samples = 0;
  double duration_s = 0.0;
};

void merge_into(std::vector<StillPose>& poses, const Period& p, const AccelFitOptions& o) {
  if (p.samples == 0 || p.duration_s < o.min_pose_s) return;
  const Eigen::Vector3d mean = p.sum / static_cast<double>(p.samples);
  const double cos_limit = std::cos(o.merge_angle_rad);
  for (auto& pose : poses) {
    if (pose.mean_accel_m_s2.normalized().dot(mean.normalized()) < cos_limit) continue;
    const double n = static_cast<double>(pose.samples + p.samples);
    pose.mean_accel_m_s2 = (pose.mean_accel_m_s2 * static_cast<double>(pose.samples) + p.sum) / n;
    pose.samples += p.samples;
    pose.duration_s += p.duration_s;
    return;
  }
  poses.push_back({mean, p.samples, p.duration_s});
}

}  // namespace

std::vector<StillPose> find_still_poses(const std::vector<fusion::ImuSample>& samples, const AccelFitOptions& o) {
  fusion::RestDetector rest(o.rest);
  std::vector<StillPose> poses;
  Period current;
  std::int64_t previous_ns = 0;
  bool first = true;
  for (const auto& s : samples) {
    if (!s.accel_m_s2 || !s.accel_m_s2->allFinite() || !s.gyro_rad_s.allFinite()) continue;
    const double dt_s = first ? 0.0 : 1e-9 * static_cast<double>(s.timestamp_ns - previous_ns);
    first = false;
    previous_ns = s.timestamp_ns;
    if (dt_s < 0.0) continue;
    if (rest.update(s.gyro_rad_s, &*s.accel_m_s2, dt_s)) {
      // The raw reading, not the detector's low-pass: the mean of the raw readings is unbiased.
      current.sum += *s.accel_m_s2;
      ++current.samples;
      current.duration_s += dt_s;
    } else {
      merge_into(poses, current, o);
      current = Period{};
    }
  }
  merge_into(poses, current, o);
  return poses;
}

AccelFitResult fit_accel_calibration(const std::vector<fusion::ImuSample>& samples, const AccelFitOptions& o) {
  AccelFitResult result;
  result.poses = find_still_poses(samples, o);
  if (result.poses.size() < o.min_poses) {
    result.error = "found " + std::to_string(result.poses.size()) + " distinct still poses, at least " +
                   std::to_string(o.min_poses) +
                   " needed: hold the device still (a few seconds each) with each axis up and down in turn";
    return result;
  }
  std::vector<Eigen::Vector3d> means;
  for (const auto& p : result.poses) means.push_back(p.mean_accel_m_s2);
  const bool full = result.poses.size() >= 9;
  const NormFit fit = refine_norm_fit(means, o.gravity_m_s2, NormFit{}, !full, 200);
  AccelCalibration c;
  c.offset_m_s2 = fit.offset;
  c.matrix = fit.matrix;
  c.misalignment_fitted = full;
  c.residual_rms_m_s2 = fit.rms;
  c.poses = result.poses;
  if (!(c.matrix.determinant() > 0.5) || !c.matrix.allFinite()) {
    result.error = "the fit did not converge to a plausible calibration (the poses may not be still)";
    return result;
  }
  result.calibration = c;
  return result;
}

}  // namespace imud::calib
