#include "imud/fusion/rest_detector.hpp"

#include <cmath>

namespace imud::fusion {

RestDetector::RestDetector(const RestDetectorParams& params)
    : params_(params),
      gyro_threshold2_(params.gyro_threshold_rad_s * params.gyro_threshold_rad_s),
      accel_threshold2_(params.accel_threshold_m_s2 * params.accel_threshold_m_s2),
      max_bias2_(params.max_bias_rad_s * params.max_bias_rad_s) {}

double RestDetector::alpha(double dt_s) {
  if (dt_s != cached_dt_s_) {
    cached_dt_s_ = dt_s;
    cached_alpha_ = -std::expm1(-dt_s / params_.filter_tau_s);
  }
  return cached_alpha_;
}

void RestDetector::reset() {
  initialized_ = false;
  accel_initialized_ = false;
  quiet_s_ = 0.0;
  at_rest_ = false;
  quiet_since_start_ = true;
}

bool RestDetector::update(const Vec3& gyro, const Vec3* accel, double dt_s) {
  if (!initialized_) {
    gyro_lp_ = gyro;
    initialized_ = true;
  }
  if (accel && !accel_initialized_) {
    accel_lp_ = *accel;
    accel_initialized_ = true;
  }
  const double a = alpha(dt_s);
  gyro_lp_ += a * (gyro - gyro_lp_);
  bool quiet = (gyro - gyro_lp_).squaredNorm() <= gyro_threshold2_ &&
               gyro_lp_.squaredNorm() <= max_bias2_;
  if (accel) {
    accel_lp_ += a * (*accel - accel_lp_);
    quiet = quiet && (*accel - accel_lp_).squaredNorm() <= accel_threshold2_;
  }
  quiet_s_ = quiet ? quiet_s_ + dt_s : 0.0;
  quiet_since_start_ = quiet_since_start_ && quiet;
  at_rest_ = quiet && quiet_s_ >= params_.min_duration_s;
  return at_rest_;
}

}  // namespace imud::fusion
