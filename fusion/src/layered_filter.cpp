#include "imud/fusion/layered_filter.hpp"

#include "imud/fusion/estimate.hpp"

#include <algorithm>
#include <cmath>

namespace imud::fusion {

LayeredFilter::LayeredFilter(const LayeredParams& params)
    : params_(params), bias_(params.bias), mag_detector_(params.mag), integrator_(params.integrator) {}

void LayeredFilter::initialize(const Quat& q_world_body) {
  q_inertial_body_ = q_world_body.normalized();
  q_tilt_ = Quat::Identity();
  q_heading_ = Quat::Identity();
  q_world_body_ = q_inertial_body_;
  accel_lp_.reset();
  rotation_lp_.reset();
  bias_world_lp_.reset();
  has_gyro_lp_ = false;
  mag_init_gain_ = 1.0;
  bias_.reset();
  mag_detector_.reset();
  integrator_.reset();
  has_previous_omega_ = false;
}

void LayeredFilter::restart_after_gap() {
  integrator_.reset();
  has_previous_omega_ = false;
}

void LayeredFilter::propagate(const Vec3& omega, double dt_s) {
  if (!params_.rates_are_interval_means) {
    if (dt_s > 0.0) q_inertial_body_ = integrator_.step(q_inertial_body_, omega, dt_s);
    else integrator_.set_previous_rate(omega);
    return;
  }
  if (dt_s > 0.0) {
    Vec3 rotvec_rad = omega * dt_s;
    // Coning: the previous interval's rotation about another axis does not commute with this one.
    if (has_previous_omega_) rotvec_rad += (dt_s * dt_s / 12.0) * previous_omega_rad_s_.cross(omega);
    q_inertial_body_ = (q_inertial_body_ * exp_rotation_vector_fast(rotvec_rad)).normalized();
  }
  previous_omega_rad_s_ = omega;
  has_previous_omega_ = true;
}

LayeredState LayeredFilter::state() const {
  LayeredState s;
  s.q_inertial_body = q_inertial_body_;
  s.q_tilt = q_tilt_;
  s.q_heading = q_heading_;
  s.bias_rad_s = bias_.bias_rad_s();
  s.mag_disturbed = mag_detector_.disturbed();
  return s;
}

void LayeredFilter::update_coefficients(double dt_s) {
  if (dt_s == cached_dt_s_ || !(dt_s > 0.0)) return;
  cached_dt_s_ = dt_s;
  accel_coeffs_ = butterworth_coefficients(params_.accel_tau_s, dt_s);
  rest_gyro_alpha_ = -std::expm1(-dt_s / params_.rest_gyro_tau_s);
  mag_gain_ = -std::expm1(-dt_s / params_.mag_tau_s);
}

void LayeredFilter::correct_tilt(const Vec3& accel, double dt_s, bool at_rest, Mat3& r6) {
  const double tau = params_.accel_tau_s;
  const Vec3 accel_inertial = q_inertial_body_ * accel;
  const Vec3& lp = accel_lp_.update(accel_inertial, dt_s, tau, accel_coeffs_);
  Vec3 up = q_tilt_ * lp;
  const double n2 = up.squaredNorm();
  if (!(n2 > 0.0)) return;
  up *= 1.0 / std::sqrt(n2);
  // Shortest rotation taking `up` to +z: axis up × ẑ = (u_y, −u_x, 0), angle acos(u_z), so
  // w = cos(θ/2) = √((1 + u_z)/2) and the vector part is sin(θ/2) / sin θ · axis = axis / (2w).
  const double w = std::sqrt(0.5 * (1.0 + up.z()));
  Quat correction;
  if (w > 1e-6) {
    const double h = 0.5 / w;
    correction = Quat(w, up.y() * h, -up.x() * h, 0.0);
  } else {
    correction = Quat(0.0, 1.0, 0.0, 0.0);  // upside down: any horizontal axis will do
  }
  q_tilt_ = (correction * q_tilt_).normalized();

  if (!params_.motion_bias || at_rest || !(dt_s > 0.0)) {
    r6 = (q_tilt_ * q_inertial_body_).toRotationMatrix();
    return;
  }
  r6 = (q_tilt_ * q_inertial_body_).toRotationMatrix();
  const Vec3& b = bias_.bias_rad_s();
  const Eigen::Vector2d rb(r6.row(0).dot(b), r6.row(1).dot(b));
  const Eigen::Vector2d& rb_lp = bias_world_lp_.update(rb, dt_s, tau, accel_coeffs_);
  const Eigen::Matrix<double, 9, 1>& r_lp =
      rotation_lp_.update(Eigen::Map<const Eigen::Matrix<double, 9, 1>>(r6.data()), dt_s, tau, accel_coeffs_);
  // The tilt layer turned by (u_y, −u_x, 0) this step; the drift it cancelled is the opposite.
  const Vec3 y(-up.y() / dt_s + rb_lp.x(), up.x() / dt_s + rb_lp.y(), 0.0);
  bias_.update_in_motion(y, Eigen::Map<const Mat3>(r_lp.data()));
}

void LayeredFilter::correct_heading(const Vec3& mag, const Mat3& r6, double dt_s) {
  const Vec3 m6 = r6 * mag;
  const double n2 = m6.squaredNorm();
  if (!(n2 > 0.0)) return;
  const double norm = std::sqrt(n2);
  double factor = 1.0;
  if (params_.mag_rejection) {
    const double dip = std::asin(std::clamp(-m6.z() / norm, -1.0, 1.0));
    factor = mag_detector_.update(norm, dip, gyro_lp_rad_s_.norm(), dt_s);
    if (mag_detector_.disturbed()) status_ |= kStatusMagDisturbed;
  }
  // The field in the full world frame: q_heading is (cos δ/2, 0, 0, sin δ/2).
  const double c = q_heading_.w() * q_heading_.w() - q_heading_.z() * q_heading_.z();
  const double s = 2.0 * q_heading_.w() * q_heading_.z();
  const double east = c * m6.x() - s * m6.y();
  const double north = s * m6.x() + c * m6.y();
  if (!(east * east + north * north > 1e-6 * n2)) return;  // field vertical: no heading in it
  // Azimuth of the field east of north; turning the world by it about +z brings it back to north.
  const double error_rad = std::atan2(east, north);
  double k = mag_gain_ * factor;
  if (mag_init_gain_ > 0.0) {
    // The first N readings are averaged (gain 1/N) until that is weaker than the steady gain.
    if (k < mag_init_gain_) k = mag_init_gain_;
    mag_init_gain_ = mag_init_gain_ / (mag_init_gain_ + 1.0);
    if (mag_init_gain_ * params_.mag_tau_s < dt_s) mag_init_gain_ = 0.0;
  }
  const double half = 0.5 * k * error_rad;
  // The step is tiny except at start-up; the exact rotation costs a sin and cos only there.
  const Quat step = std::abs(half) < 1e-3 ? Quat(1.0 - 0.5 * half * half, 0.0, 0.0, half)
                                          : Quat(std::cos(half), 0.0, 0.0, std::sin(half));
  q_heading_ = (step * q_heading_).normalized();
}

void LayeredFilter::update(const FilterStep& step) {
  status_ = 0;
  const double dt = step.dt_s;
  update_coefficients(dt);
  propagate(step.omega_body_rad_s - bias_.bias_rad_s(), dt);
  if (!has_gyro_lp_) {
    gyro_lp_rad_s_ = step.omega_body_rad_s;
    has_gyro_lp_ = true;
  } else if (dt > 0.0) {
    gyro_lp_rad_s_ += rest_gyro_alpha_ * (step.omega_body_rad_s - gyro_lp_rad_s_);
  }
  if (dt > 0.0) bias_.predict(dt);

  Mat3 r6;
  if (step.accel_m_s2) {
    correct_tilt(*step.accel_m_s2, dt, step.at_rest, r6);
  } else {
    status_ |= kStatusAccelRejected;
    r6 = (q_tilt_ * q_inertial_body_).toRotationMatrix();
  }
  if (step.at_rest && params_.rest_bias && dt > 0.0) bias_.update_at_rest(gyro_lp_rad_s_);
  if (step.mag_uT) correct_heading(*step.mag_uT, r6, dt);

  q_world_body_ = q_heading_ * q_tilt_ * q_inertial_body_;
  if (!accel_lp_.settled(params_.accel_tau_s)) status_ |= kStatusInitializing;
}

}  // namespace imud::fusion
