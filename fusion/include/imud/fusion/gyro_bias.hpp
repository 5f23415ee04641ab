#pragma once
// Gyro bias from rest: while the rest detector says still, the gyro measures its bias plus noise.
// The estimate is the running mean of the gyro over all rest samples so far, turning into an
// exponential average with time constant tau_s once that much rest time has been seen, so a bias
// that drifts with temperature is followed at later rests. Outside rest the estimate is held.

#include "imud/fusion/rotation.hpp"

namespace imud::fusion {

struct GyroBiasParams {
  /// Averaging time constant at rest [s]; default 5; range > 0.
  double tau_s = 5.0;
  /// Initial bias [rad/s] (from a calibration); default zero.
  Vec3 initial_rad_s = Vec3::Zero();
};

class GyroBiasEstimator {
 public:
  explicit GyroBiasEstimator(const GyroBiasParams& params = {})
      : params_(params), bias_rad_s_(params.initial_rad_s) {}

  /// One rest sample (gyro as measured) over dt_s.
  void update_at_rest(const Vec3& gyro_rad_s, double dt_s) {
    rest_time_s_ += dt_s;
    ++rest_samples_;
    const double mean_weight = 1.0 / static_cast<double>(rest_samples_);
    const double tau_weight = dt_s / params_.tau_s;
    bias_rad_s_ += (mean_weight > tau_weight ? mean_weight : tau_weight) * (gyro_rad_s - bias_rad_s_);
  }
  const Vec3& bias_rad_s() const { return bias_rad_s_; }
  /// Shifts the estimate (a filter that estimates a bias correction of its own hands it over).
  void add(const Vec3& delta_rad_s) { bias_rad_s_ += delta_rad_s; }
  bool has_rest_estimate() const { return rest_samples_ > 0; }
  double rest_time_s() const { return rest_time_s_; }

 private:
  GyroBiasParams params_;
  Vec3 bias_rad_s_;
  double rest_time_s_ = 0.0;
  unsigned long rest_samples_ = 0;
};

}  // namespace imud::fusion
