#pragma once
// Batch magnetometer calibration: hard and soft iron from readings taken while the device is turned
// through many directions. Model (the tracker's, sensor_calibration.hpp): m_cal = S (m_raw − h).
// The raw readings lie on an ellipsoid; fit_ellipsoid (Li and Griffiths 2004) gives its centre h and
// shape A, (m − h)ᵀ A (m − h) = 1, and S = F · A^½ (the symmetric square root), so that every
// calibrated reading has the norm F. A symmetric S is the one soft iron that adds no rotation of its
// own. F is the local field when it is known (a world magnetic model); otherwise F keeps the readings'
// own scale (det S = 1: F is the geometric mean of the ellipsoid's semi-axes).
// Readings far off the first fit (a passing disturbance) are dropped and the fit is repeated; the
// answer is then refined geometrically (norm_fit.hpp: least squares in ‖S (m − h)‖ − F itself).

#include "imud/calib/sphere_coverage.hpp"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace imud::calib {

struct MagFitOptions {
  /// The local field's magnitude [µT]; nullopt: the readings' own scale (det S = 1).
  std::optional<double> field_uT;
  /// Share of the 26 direction cells (sphere_coverage.hpp) the calibrated readings must reach.
  double min_coverage = 0.5;
  /// Readings whose norm after the first fit is off by more than this many robust standard
  /// deviations are dropped before the final fit.
  double outlier_sigma = 4.0;
  /// Largest ratio of S's eigenvalues accepted; beyond it the fit is reported as implausible.
  double max_axis_ratio = 1.6;
  /// Refine the algebraic fit geometrically (norm_fit.hpp).
  bool geometric = true;
};

struct MagCalibration {
  Eigen::Vector3d hard_iron_uT = Eigen::Vector3d::Zero();
  Eigen::Matrix3d soft_iron = Eigen::Matrix3d::Identity();
  double field_uT = 0.0;           // the calibrated readings' norm F
  double residual_rms_uT = 0.0;    // RMS of ‖S (m − h)‖ − F over the readings kept
  std::size_t readings_used = 0;
  std::size_t readings_dropped = 0;  // outliers
  SphereCoverage coverage;         // of the calibrated directions
};

struct MagFitResult {
  std::optional<MagCalibration> calibration;
  std::string error;  // why not; names the missing directions when coverage is short
  /// The coverage, also when the fit failed (then of the readings around their mean).
  SphereCoverage coverage;
};

MagFitResult fit_mag_calibration(const std::vector<Eigen::Vector3d>& mag_uT, const MagFitOptions& options = {});

}  // namespace imud::calib
