#include "imud/fusion/bias_kalman.hpp"

#include <algorithm>

namespace imud::fusion {

BiasKalman::BiasKalman(const BiasKalmanParams& params)
    : params_(params), p0_(params.initial_sigma_rad_s * params.initial_sigma_rad_s) {
  reset();
}

void BiasKalman::reset() {
  state_.bias_rad_s.setZero();
  state_.covariance = p0_ * Mat3::Identity();
}

void BiasKalman::predict(double dt_s) {
  if (!(dt_s > 0.0)) return;
  if (dt_s != cached_dt_s_) {
    cached_dt_s_ = dt_s;
    const double f = params_.forget_sigma_rad_s;
    v_ = f * f * dt_s / params_.forget_time_s;
    const double m2 = params_.motion_sigma_rad_s * params_.motion_sigma_rad_s;
    const double r2 = params_.rest_sigma_rad_s * params_.rest_sigma_rad_s;
    w_motion_ = m2 * m2 / v_ + m2;
    w_vertical_ = w_motion_ / std::max(params_.vertical_weight, 1e-10);
    w_heading_ = w_motion_ / std::max(params_.heading_weight, 1e-10);
    w_rest_ = r2 * r2 / v_ + r2;
  }
  Mat3& p = state_.covariance;
  for (int i = 0; i < 3; ++i)
    if (p(i, i) < p0_) p(i, i) += v_;
}

void BiasKalman::update_at_rest(const Vec3& gyro_lowpass_rad_s) {
  if (cached_dt_s_ < 0.0) return;
  correct(gyro_lowpass_rad_s - state_.bias_rad_s, Mat3::Identity(), Vec3::Constant(w_rest_));
}

void BiasKalman::update_in_motion(const Vec3& y_world_rad_s, const Mat3& h, bool vertical_measured,
                                  double start_up_variance) {
  if (cached_dt_s_ < 0.0) return;
  const Vec3 hb = h * state_.bias_rad_s;
  const double y_z = vertical_measured ? y_world_rad_s.z() : 0.0;
  const Vec3 error(y_world_rad_s.x() - hb.x(), y_world_rad_s.y() - hb.y(), y_z - hb.z());
  const double w = w_motion_ + start_up_variance;
  correct(error, h, Vec3(w, w, vertical_measured ? w_heading_ : w_vertical_));
}

void BiasKalman::correct(const Vec3& error, const Mat3& h, const Vec3& w_diag) {
  const double clip = params_.clip_rad_s;
  const Vec3 e = error.cwiseMax(-clip).cwiseMin(clip);
  Mat3& p = state_.covariance;
  const Mat3 pht = p * h.transpose();
  Mat3 s = h * pht;
  s.diagonal() += w_diag;
  const Mat3 k = pht * s.inverse();
  state_.bias_rad_s = (state_.bias_rad_s + k * e).cwiseMax(-clip).cwiseMin(clip);
  p -= k * h * p;
  p = 0.5 * (p + p.transpose()).eval();  // keeps P symmetric against rounding
}

}  // namespace imud::fusion
