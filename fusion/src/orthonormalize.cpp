#include "imud/fusion/orthonormalize.hpp"

#include <Eigen/SVD>

namespace imud::fusion {

Mat3 gram_schmidt(const Mat3& M) {
  const Vec3 c0 = M.col(0).normalized();
  const Vec3 c1 = (M.col(1) - M.col(1).dot(c0) * c0).normalized();
  Mat3 R;
  R.col(0) = c0;
  R.col(1) = c1;
  R.col(2) = c0.cross(c1);
  return R;
}

Mat3 nearest_rotation(const Mat3& M) {
  const Eigen::JacobiSVD<Mat3> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Mat3 U = svd.matrixU();
  const Mat3 V = svd.matrixV();
  Mat3 D = Mat3::Identity();
  D(2, 2) = (U * V.transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return U * D * V.transpose();
}

double orthonormality_error(const Mat3& M) { return (M.transpose() * M - Mat3::Identity()).norm(); }

}  // namespace imud::fusion
