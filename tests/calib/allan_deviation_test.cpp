// The Allan deviation against its closed forms: white noise of density N gives σ(τ) = N/√τ, a
// random walk of the rate with K gives σ(τ) = K √(τ/3) (IEEE Std 952, annex C); the confidence
// bounds contain the closed form; and a simulated gyro with both recovers N and K within 10 %,
// the same recipe as the simulator's sensor model (σ per sample N √rate, bias += K √Δt N(0, 1)).
#include "imud/calib/allan_deviation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace imud::calib {
namespace {

std::vector<double> simulate(double n_density, double k_rrw, double rate_hz, double duration_s, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  const double dt = 1.0 / rate_hz;
  const auto count = static_cast<std::size_t>(duration_s * rate_hz);
  std::vector<double> out(count);
  double bias = 0.0;
  for (auto& v : out) {
    bias += k_rrw * std::sqrt(dt) * normal(rng);
    v = bias + n_density * std::sqrt(rate_hz) * normal(rng);
  }
  return out;
}

TEST(AllanDeviation, WhiteNoiseFollowsMinusOneHalfSlope) {
  const double n = 2.4e-4;
  const auto curve = overlapping_allan_deviation(simulate(n, 0.0, 200.0, 600.0, 1), 1.0 / 200.0);
  ASSERT_GT(curve.size(), 30u);
  int inside = 0;
  for (const auto& p : curve) {
    const double expected = n / std::sqrt(p.tau_s);
    EXPECT_NEAR(p.deviation / expected, 1.0, 0.25) << p.tau_s;
    inside += (p.lower <= expected && expected <= p.upper) ? 1 : 0;
  }
  // One standard error: about two thirds of the points hold the truth.
  EXPECT_GT(inside, static_cast<int>(curve.size()) / 2);
  const AllanNoise fit = fit_allan_noise(curve);
  EXPECT_NEAR(fit.white / n, 1.0, 0.05);
}

TEST(AllanDeviation, ConstantRateHasZeroDeviation) {
  const auto curve = overlapping_allan_deviation(std::vector<double>(1000, 0.3), 0.01);
  ASSERT_FALSE(curve.empty());
  for (const auto& p : curve) EXPECT_LT(p.deviation, 1e-12);
  EXPECT_DOUBLE_EQ(curve.front().tau_s, 0.01);
  EXPECT_LE(curve.back().tau_s, 1000 * 0.01 / 9);
}

TEST(AllanDeviation, RecoversWhiteNoiseAndRateRandomWalk) {
  // BMI088-like gyro density and a rate random walk that crosses it at τ ≈ 40 s; two hours at 100 Hz.
  const double n = 2.443e-4, k = 1.0e-5;
  for (unsigned seed : {3u, 4u, 5u}) {
    const auto curve = overlapping_allan_deviation(simulate(n, k, 100.0, 7200.0, seed), 0.01);
    const AllanNoise fit = fit_allan_noise(curve);
    std::printf("seed %u: N %.4g (true %.4g), K %.4g (true %.4g), B %.3g\n", seed, fit.white, n,
                fit.rate_random_walk, k, fit.bias_instability);
    EXPECT_NEAR(fit.white / n, 1.0, 0.10) << seed;
    EXPECT_NEAR(fit.rate_random_walk / k, 1.0, 0.10) << seed;
  }
}

}  // namespace
}  // namespace imud::calib
