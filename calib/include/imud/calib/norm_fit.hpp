#pragma once
// The geometric refinement shared by the magnetometer and accelerometer calibrations: find h and a
// symmetric S that minimise Σ (‖S (x_k − h)‖ − F)², the error in the calibrated norm itself, by
// Levenberg–Marquardt from a starting guess. (The algebraic ellipsoid fit minimises a different,
// unevenly weighted quantity; with readings that do not cover the sphere evenly the two differ.)
// F is held fixed, since scaling S and F together changes nothing.

#include <Eigen/Core>

#include <vector>

namespace imud::calib {

struct NormFit {
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // h
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();  // S, symmetric
  double rms = 0.0;  // RMS of ‖S (x − h)‖ − F
  int iterations = 0;
};

/// `diagonal`: S is kept diagonal (scale factors only, 6 unknowns instead of 9), for too few
/// distinct directions to tell misalignment apart.
NormFit refine_norm_fit(const std::vector<Eigen::Vector3d>& points, double norm, const NormFit& start,
                        bool diagonal = false, int max_iterations = 50);

}  // namespace imud::calib
