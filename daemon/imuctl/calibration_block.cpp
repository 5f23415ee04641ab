#include "calibration_block.hpp"

#include <cstdio>

namespace imud::imuctl {

std::string toml_vector(const Eigen::Vector3d& v) {
  char text[128];
  std::snprintf(text, sizeof text, "[%.6g, %.6g, %.6g]", v.x(), v.y(), v.z());
  return text;
}

std::string toml_matrix(const Eigen::Matrix3d& m) {
  std::string out = "[";
  for (int r = 0; r < 3; ++r) out += (r ? ", " : "") + toml_vector(m.row(r).transpose());
  return out + "]";
}

}  // namespace imud::imuctl
