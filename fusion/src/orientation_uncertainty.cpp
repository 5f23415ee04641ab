#include "imud/fusion/orientation_uncertainty.hpp"

#include "imud/fusion/imu_sample.hpp"

#include "degrees.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace imud::fusion {

namespace {
constexpr double kCap_deg = 180.0;

double std_deg_of(double drift_rad, double var_rad2) {
  const double deg = std::sqrt(drift_rad * drift_rad + var_rad2) * detail::kDegPerRad;
  return std::isfinite(deg) ? std::min(deg, kCap_deg) : kCap_deg;
}

/// The running mean square: the first value as it is, then an exponential average.
void average(double& mean, bool& has, double value, double alpha) {
  if (!has) {
    mean = value;
    has = true;
  } else {
    mean += alpha * (value - mean);
  }
}
}  // namespace

OrientationUncertainty::OrientationUncertainty(double accel_bias_sigma_m_s2) {
  const double a = accel_bias_sigma_m_s2 / kStandardGravity_m_s2;
  accel_bias_var_rad2_ = std::isfinite(a) ? a * a : 0.0;
}

void OrientationUncertainty::reset() {
  const double h = s_.sigma_bias_horizontal_rad_s;
  const double z = s_.sigma_bias_vertical_rad_s;
  s_ = OrientationUncertaintyState{};
  s_.sigma_bias_horizontal_rad_s = h;
  s_.sigma_bias_vertical_rad_s = z;
}

void OrientationUncertainty::set_bias_covariance(const Mat3& p_body, const Mat3& r) {
  const Mat3 p_world = r * p_body * r.transpose();
  s_.sigma_bias_horizontal_rad_s = std::sqrt(std::max(0.0, 0.5 * (p_world(0, 0) + p_world(1, 1))));
  s_.sigma_bias_vertical_rad_s = std::sqrt(std::max(0.0, p_world(2, 2)));
}

void OrientationUncertainty::propagate(double dt_s) {
  if (!(dt_s > 0.0)) return;
  s_.tilt_drift_rad += s_.sigma_bias_horizontal_rad_s * dt_s;
  s_.heading_drift_rad += s_.sigma_bias_vertical_rad_s * dt_s;
  // Beyond a half turn the angle is unknown anyway: keep the numbers finite over any run.
  s_.tilt_drift_rad = std::min(s_.tilt_drift_rad, std::numbers::pi);
  s_.heading_drift_rad = std::min(s_.heading_drift_rad, std::numbers::pi);
}

void OrientationUncertainty::correct_tilt(double alpha, double angle_rad2, double residual_alpha) {
  average(s_.tilt_residual_rad2, s_.has_tilt_residual, 0.5 * angle_rad2, residual_alpha);
  const double keep = 1.0 - alpha;
  s_.tilt_drift_rad *= keep;
  s_.tilt_noise_var_rad2 = keep * keep * s_.tilt_noise_var_rad2 + alpha * alpha * s_.tilt_residual_rad2;
}

void OrientationUncertainty::correct_heading(double alpha, double azimuth_rad, double residual_alpha,
                                             double horizontal, double vertical) {
  // Capped: a field within about 6° of the vertical gives no heading worth a number anyway.
  s_.tan_dip = horizontal > 0.1 * std::abs(vertical) ? std::abs(vertical) / horizontal : 10.0;
  average(s_.heading_residual_rad2, s_.has_heading_residual, azimuth_rad * azimuth_rad, residual_alpha);
  const double keep = 1.0 - alpha;
  s_.heading_drift_rad *= keep;
  s_.heading_noise_var_rad2 = keep * keep * s_.heading_noise_var_rad2 + alpha * alpha * s_.heading_residual_rad2;
}

OrientationStd OrientationUncertainty::std_deg() const {
  OrientationStd out;
  const double tilt_var_rad2 = s_.tilt_noise_var_rad2 + accel_bias_var_rad2_;
  out.roll_deg = std_deg_of(s_.tilt_drift_rad, tilt_var_rad2);
  out.pitch_deg = out.roll_deg;
  const double tilt_into_heading =
      s_.has_heading_residual ? s_.tan_dip * s_.tan_dip * (s_.tilt_drift_rad * s_.tilt_drift_rad + tilt_var_rad2) : 0.0;
  out.heading_deg = std_deg_of(s_.heading_drift_rad, s_.heading_noise_var_rad2 + tilt_into_heading);
  return out;
}

}  // namespace imud::fusion
