#pragma once
// Accelerometer calibration from still poses: model (sensor_calibration.hpp) a_cal = M (a_raw − b).
// At rest the calibrated reading is gravity, whatever the pose, so ‖M (ā_k − b)‖ = g for the mean
// ā_k of every still pose; M and b are fitted to that (norm_fit.hpp, Levenberg–Marquardt from
// M = I, b = 0). Still poses are the rest periods of the tracker's own rest detector
// (rest_detector.hpp), each averaged over its length; poses within `merge_angle_rad` of another are
// one direction. M is taken symmetric (offsets, scale factors and the three misalignments a norm can
// see; the rest is a rotation, which the mounting describes): 9 unknowns, which needs at least 9
// distinct poses. With 6 to 8, M is diagonal (offsets and scale factors only).

#include "imud/fusion/imu_sample.hpp"
#include "imud/fusion/rest_detector.hpp"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace imud::calib {

struct StillPose {
  Eigen::Vector3d mean_accel_m_s2;
  std::size_t samples = 0;
  double duration_s = 0.0;
};

struct AccelFitOptions {
  double gravity_m_s2 = fusion::kStandardGravity_m_s2;
  fusion::RestDetectorParams rest;
  /// A rest shorter than this is not a pose [s].
  double min_pose_s = 1.0;
  /// Rest periods whose mean directions are closer than this are the same pose [rad]; default 10°.
  double merge_angle_rad = 0.17453292519943295;
  std::size_t min_poses = 6;
};

struct AccelCalibration {
  Eigen::Vector3d offset_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();
  bool misalignment_fitted = false;  // false: M diagonal (fewer than 9 poses)
  double residual_rms_m_s2 = 0.0;    // RMS of ‖M (ā − b)‖ − g over the poses
  std::vector<StillPose> poses;
};

struct AccelFitResult {
  std::optional<AccelCalibration> calibration;
  std::string error;
  std::vector<StillPose> poses;  // also when the fit failed
};

/// The still poses of a recording, merged by direction.
std::vector<StillPose> find_still_poses(const std::vector<fusion::ImuSample>& samples, const AccelFitOptions& options);

AccelFitResult fit_accel_calibration(const std::vector<fusion::ImuSample>& samples, const AccelFitOptions& options = {});

}  // namespace imud::calib
