#pragma once
// Overlapping Allan deviation of a rate signal (IEEE Std 952-1997, annex C), with the usual
// confidence bound of ±σ / √(2 (N/m − 1)) for N samples and clusters of m, and the noise terms read
// off the curve by fitting the three slopes together:
//   σ²(τ) = N²/τ + (2 ln 2 / π) B² + K² τ / 3
// N: white noise (angle or velocity random walk) [units/√Hz = units·s^-½ ... units/s·√s],
// B: bias instability (the flat floor, B = σ_min / 0.664), K: rate random walk [units/s/√Hz].
// The fit is linear in (N², B², K²), weighted by each point's confidence, with no term negative.
// Units: the simulator's (sim/imu_model.hpp), so the numbers go into a scenario's [imu.gyro] and
// [imu.accel] as noise_density and bias_random_walk.

#include <cstddef>
#include <vector>

namespace imud::calib {

struct AllanPoint {
  double tau_s = 0.0;
  double deviation = 0.0;  // σ(τ), in the signal's units
  double lower = 0.0;      // confidence bound (one standard error)
  double upper = 0.0;
  std::size_t cluster_size = 0;
};

/// `rate`: samples at a constant interval dt_s. τ from dt_s to the length / 9, about
/// points_per_decade per decade.
std::vector<AllanPoint> overlapping_allan_deviation(const std::vector<double>& rate, double dt_s,
                                                    int points_per_decade = 10);

struct AllanNoise {
  double white = 0.0;              // N [units/√Hz]
  double bias_instability = 0.0;   // B [units]
  double rate_random_walk = 0.0;   // K [units/s/√Hz]
};

AllanNoise fit_allan_noise(const std::vector<AllanPoint>& curve);

}  // namespace imud::calib
