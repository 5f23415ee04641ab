#include "imud/calib/norm_fit.hpp"

#include <Eigen/Cholesky>

#include <cmath>

namespace imud::calib {
namespace {

// Unknowns: h (3), then S's entries xx, yy, zz, xy, xz, yz (the last three absent when diagonal).
constexpr int kSymmetric[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};

double cost(const std::vector<Eigen::Vector3d>& points, double norm, const NormFit& f) {
  double sum = 0.0;
  for (const auto& x : points) {
    const double r = (f.matrix * (x - f.offset)).norm() - norm;
    sum += r * r;
  }
  return sum;
}

}  // namespace

NormFit refine_norm_fit(const std::vector<Eigen::Vector3d>& points, double norm, const NormFit& start, bool diagonal,
                        int max_iterations) {
  const int n = diagonal ? 6 : 9;
  NormFit f = start;
  if (diagonal) f.matrix = Eigen::Matrix3d(f.matrix.diagonal().asDiagonal());
  double current = cost(points, norm, f);
  double lambda = 1e-3;
  for (int it = 0; it < max_iterations; ++it) {
    Eigen::MatrixXd jtj = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd jtr = Eigen::VectorXd::Zero(n);
    Eigen::VectorXd j(n);
    for (const auto& x : points) {
      const Eigen::Vector3d d = x - f.offset;
      const Eigen::Vector3d u = f.matrix * d;
      const double len = u.norm();
      if (!(len > 0.0)) continue;
      const Eigen::Vector3d g = u / len;  // ∂‖u‖/∂u
      j.head<3>() = -(f.matrix.transpose() * g);
      for (int p = 0; p < n - 3; ++p) {
        const int a = kSymmetric[p][0], b = kSymmetric[p][1];
        // ∂u/∂S_ab for a symmetric S: e_a d_b + e_b d_a (once on the diagonal).
        j[3 + p] = a == b ? g[a] * d[a] : g[a] * d[b] + g[b] * d[a];
      }
      jtj.selfadjointView<Eigen::Lower>().rankUpdate(j);
      jtr += j * (len - norm);
    }
    jtj = jtj.selfadjointView<Eigen::Lower>();
    bool improved = false;
    for (int attempt = 0; attempt < 10 && !improved; ++attempt) {
      Eigen::MatrixXd damped = jtj;
      damped.diagonal() += lambda * jtj.diagonal().cwiseMax(1e-12);
      const Eigen::VectorXd step = damped.ldlt().solve(-jtr);
      NormFit trial = f;
      trial.offset += step.head<3>();
      for (int p = 0; p < n - 3; ++p) {
        const int a = kSymmetric[p][0], b = kSymmetric[p][1];
        trial.matrix(a, b) += step[3 + p];
        if (a != b) trial.matrix(b, a) = trial.matrix(a, b);
      }
      const double c = cost(points, norm, trial);
      if (c < current) {
        const double relative = (current - c) / current;
        f = trial;
        current = c;
        lambda = std::max(lambda / 10.0, 1e-12);
        improved = true;
        f.iterations = it + 1;
        if (relative < 1e-12) it = max_iterations;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;
  }
  f.rms = points.empty() ? 0.0 : std::sqrt(current / static_cast<double>(points.size()));
  return f;
}

}  // namespace imud::calib
