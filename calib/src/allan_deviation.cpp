#include "imud/calib/allan_deviation.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <numbers>

namespace imud::calib {

std::vector<AllanPoint> overlapping_allan_deviation(const std::vector<double>& rate, double dt_s,
                                                    int points_per_decade) {
  std::vector<AllanPoint> out;
  const std::size_t n = rate.size();
  if (n < 9 || !(dt_s > 0.0)) return out;
  // θ_k, the integral of the rate up to sample k (θ_0 = 0), in long double: the second differences
  // of a long sum lose digits otherwise.
  std::vector<long double> theta(n + 1, 0.0L);
  for (std::size_t k = 0; k < n; ++k) theta[k + 1] = theta[k] + static_cast<long double>(rate[k]) * dt_s;
  const std::size_t max_m = n / 9;
  std::size_t previous = 0;
  for (int step = 0;; ++step) {
    const auto m = static_cast<std::size_t>(std::floor(std::pow(10.0, static_cast<double>(step) / points_per_decade)));
    if (m > max_m) break;
    if (m == previous) continue;
    previous = m;
    const double tau = static_cast<double>(m) * dt_s;
    long double sum = 0.0L;
    const std::size_t terms = n + 1 - 2 * m;
    for (std::size_t k = 0; k < terms; ++k) {
      const long double d = theta[k + 2 * m] - 2.0L * theta[k + m] + theta[k];
      sum += d * d;
    }
    const double avar = static_cast<double>(sum / (2.0L * static_cast<long double>(tau) * tau * terms));
    const double dev = std::sqrt(avar);
    const double error = 1.0 / std::sqrt(2.0 * (static_cast<double>(n) / static_cast<double>(m) - 1.0));
    out.push_back({tau, dev, dev * (1.0 - error), dev * (1.0 + error), m});
  }
  return out;
}

AllanNoise fit_allan_noise(const std::vector<AllanPoint>& curve) {
  // σ² = a/τ + b + c τ with a = N², b = (2 ln 2 / π) B², c = K²/3; each row weighted by 1/(σ² e):
  // the relative error of σ² is about twice that of σ.
  const double floor_factor = 2.0 * std::log(2.0) / std::numbers::pi;
  const Eigen::Index rows = static_cast<Eigen::Index>(curve.size());
  Eigen::MatrixXd a(rows, 3);
  Eigen::VectorXd y(rows);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const AllanPoint& p = curve[static_cast<std::size_t>(i)];
    const double var = p.deviation * p.deviation;
    const double rel = std::max(2.0 * (p.upper - p.deviation) / std::max(p.deviation, 1e-300), 1e-6);
    const double w = 1.0 / (var * rel);
    a.row(i) << w / p.tau_s, w, w * p.tau_s;
    y[i] = w * var;
  }
  // Every subset of the three terms; the best fit with no negative coefficient.
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  double best_cost = std::numeric_limits<double>::infinity();
  for (int mask = 1; mask < 8; ++mask) {
    std::vector<int> cols;
    for (int c = 0; c < 3; ++c)
      if (mask & (1 << c)) cols.push_back(c);
    Eigen::MatrixXd sub(rows, static_cast<Eigen::Index>(cols.size()));
    for (std::size_t c = 0; c < cols.size(); ++c) sub.col(static_cast<Eigen::Index>(c)) = a.col(cols[c]);
    const Eigen::VectorXd x = sub.colPivHouseholderQr().solve(y);
    if ((x.array() < 0.0).any()) continue;
    const double cost = (sub * x - y).squaredNorm();
    if (cost < best_cost) {
      best_cost = cost;
      best.setZero();
      for (std::size_t c = 0; c < cols.size(); ++c) best[cols[c]] = x[static_cast<Eigen::Index>(c)];
    }
  }
  AllanNoise noise;
  noise.white = std::sqrt(best[0]);
  noise.bias_instability = std::sqrt(best[1] / floor_factor);
  noise.rate_random_walk = std::sqrt(3.0 * best[2]);
  return noise;
}

}  // namespace imud::calib
