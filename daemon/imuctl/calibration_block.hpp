#pragma once
// The `[device.calibration]` block `imuctl calibrate` prints for the configuration file
// (imud.toml(5)); every number with enough digits to reproduce the fit.
#include <Eigen/Core>

#include <string>

namespace imud::imuctl {

std::string toml_vector(const Eigen::Vector3d& v);
std::string toml_matrix(const Eigen::Matrix3d& m);

}  // namespace imud::imuctl
