#include "imud/fusion/layered_filter.hpp"

#include "imud/fusion/estimate.hpp"

#include <algorithm>
#include <cmath>

namespace imud::fusion {

namespace {
// Hamilton products with a factor known to have zero components, written out: Eigen's general
// product does 16 multiplies and cannot know that a tilt correction has no z part or that the
// heading layer turns about z only.

/// c ⊗ q for c = (w, x, y, 0): a rotation about a horizontal axis.
inline Quat horizontal_times(double cw, double cx, double cy, const Quat& q) {
  return Quat(cw * q.w() - cx * q.x() - cy * q.y(), cw * q.x() + cx * q.w() + cy * q.z(),
              cw * q.y() - cx * q.z() + cy * q.w(), cw * q.z() + cx * q.y() - cy * q.x());
}

/// h ⊗ q for h = (w, 0, 0, z): a rotation about the vertical.
inline Quat vertical_times(const Quat& h, const Quat& q) {
  return Quat(h.w() * q.w() - h.z() * q.z(), h.w() * q.x() - h.z() * q.y(),
              h.w() * q.y() + h.z() * q.x(), h.w() * q.z() + h.z() * q.w());
}
}  // namespace

LayeredFilter::LayeredFilter(const LayeredParams& params)
    : params_(params), integrator_(params.integrator), mag_detector_(params.mag), bias_(params.bias),
      uncertainty_(params.accel_bias_sigma_m_s2) {}

void LayeredFilter::initialize(const Quat& q_world_body) {
  q_inertial_body_ = q_world_body.normalized();
  q_tilt_ = Quat::Identity();
  q_heading_ = Quat::Identity();
  q_world_body_ = q_inertial_body_;
  accel_lp_.reset();
  rotation_lp_.reset();
  bias_world_lp_.reset();
  has_gyro_lp_ = false;
  heading_elapsed_s_ = 0.0;
  field6_sum_uT_.setZero();
  field6_readings_ = 0;
  heading_started_ = false;
  last_heading_steady_ = false;
  inv_accel_lp_norm_ = 0.0;
  tilt_start_up_ = TiltStartUp{};
  has_vertical_lp_ = false;
  window_ = BiasWindow{};
  mag_init_gain_ = 1.0;
  bias_.reset();
  uncertainty_.reset();
  uncertainty_.set_bias_covariance(bias_.state().covariance, q_inertial_body_.toRotationMatrix());
  mag_detector_.reset();
  integrator_.reset();
  has_previous_omega_ = false;
  held_rate_.reset();
  lost_rows_ = LostRowsBridge{};
  q_inertial_at_gyro_ = q_inertial_body_;
  gyro_elapsed_s_ = 0.0;
  accel_elapsed_s_ = 0.0;
  mag_elapsed_s_ = 0.0;
  clipped_ = false;
  catching_up_ = false;
  clip_bridge_.reset();
}

void LayeredFilter::restart_after_gap() {
  integrator_.reset();
  has_previous_omega_ = false;
  held_rate_.reset();
  lost_rows_ = LostRowsBridge{};
  q_inertial_at_gyro_ = q_inertial_body_;
  gyro_elapsed_s_ = 0.0;
}

void LayeredFilter::field_calibration_changed() {
  mag_detector_.reset();
  field6_sum_uT_.setZero();  // read under the old calibration
  field6_readings_ = 0;
  mag_init_gain_ = 1.0;
  last_heading_steady_ = false;
}

void LayeredFilter::start_catch_up() {
  catch_up_left_s_ = params_.accel_tau_s;
  catching_up_ = true;
}

void LayeredFilter::propagate(const Vec3& omega, double row_dt_s, bool held, bool long_step, double reading_dt_s) {
  gyro_elapsed_s_ += row_dt_s;
  if (held) {
    // Between readings the state stays at the last one; the published orientation is predicted
    // from it along the rate's line through the last two readings (HeldRateLine, integrators.hpp).
    if (gyro_elapsed_s_ > 0.0)
      q_inertial_body_ = q_inertial_at_gyro_ * exp_rotation_vector_fast(held_rate_.rotation_rad(omega, gyro_elapsed_s_));
    return;
  }
  const double dt_s = gyro_elapsed_s_;
  gyro_elapsed_s_ = 0.0;
  q_inertial_body_ = q_inertial_at_gyro_;
  if (!params_.rates_are_interval_means) {
    if (dt_s > 0.0) q_inertial_body_ = integrator_.step(q_inertial_body_, omega, dt_s);
    else integrator_.set_previous_rate(omega);
    q_inertial_at_gyro_ = q_inertial_body_;
    return;
  }
  if (dt_s > 0.0 && long_step && has_previous_omega_) {
    // Rows lost: this reading is the mean over its own interval only, not over the step; the rate
    // in between is bridged from the readings at the step's two ends (bridge_lost_rows).
    // The bridge stays open until the next reading gives the slope at its end (LostRowsBridge).
    q_inertial_body_ =
        bridge_lost_rows(q_inertial_body_, previous_omega_rad_s_, held_rate_, omega, dt_s, reading_dt_s, &lost_rows_);
  } else if (dt_s > 0.0) {
    Vec3 rotvec_rad = omega * dt_s;
    // Coning: the previous interval's rotation about another axis does not commute with this one.
    if (has_previous_omega_) rotvec_rad += (dt_s * dt_s / 12.0) * previous_omega_rad_s_.cross(omega);
    // Both factors are unit; the product is renormalized once per bias window (update()).
    q_inertial_body_ = q_inertial_body_ * exp_rotation_vector_fast(rotvec_rad);
    if (lost_rows_.open) q_inertial_body_ = close_lost_rows_bridge(lost_rows_, q_inertial_body_, rotvec_rad, omega, dt_s);
  } else {
    lost_rows_.open = false;
  }
  q_inertial_at_gyro_ = q_inertial_body_;
  held_rate_.new_reading(omega, has_previous_omega_ ? &previous_omega_rad_s_ : nullptr, dt_s, long_step);
  previous_omega_rad_s_ = omega;
  has_previous_omega_ = true;
}

LayeredState LayeredFilter::state() const {
  LayeredState s;
  s.q_inertial_body = q_inertial_body_;
  s.q_tilt = q_tilt_;
  s.q_heading = q_heading_;
  s.q_world_body = q_world_body_;
  s.status = status_;
  s.q_inertial_at_gyro = q_inertial_at_gyro_;
  s.gyro_elapsed_s = gyro_elapsed_s_;
  s.previous_omega_rad_s = previous_omega_rad_s_;
  s.has_previous_omega = has_previous_omega_;
  s.held_rate = held_rate_;
  s.lost_rows = lost_rows_;
  s.integrator_previous_rate_rad_s = integrator_.previous_rate();
  s.clip = clip_bridge_.state();
  s.clipped = clipped_;
  s.catching_up = catching_up_;
  s.catch_up_left_s = catch_up_left_s_;
  s.accel_lp = accel_lp_.state();
  s.inv_accel_lp_norm = inv_accel_lp_norm_;
  s.tilt_start_up = tilt_start_up_;
  s.accel_elapsed_s = accel_elapsed_s_;
  s.mag_elapsed_s = mag_elapsed_s_;
  s.heading_elapsed_s = heading_elapsed_s_;
  s.field6_sum_uT = field6_sum_uT_;
  s.field6_readings = field6_readings_;
  s.heading_started = heading_started_;
  s.last_heading_steady = last_heading_steady_;
  s.mag_init_gain = mag_init_gain_;
  s.mag = mag_detector_.state();
  s.bias = bias_.state();
  s.gyro_lp_rad_s = gyro_lp_rad_s_;
  s.has_gyro_lp = has_gyro_lp_;
  s.rotation_lp = rotation_lp_.state();
  s.bias_world_lp = bias_world_lp_.state();
  s.vertical_row_lp = vertical_row_lp_;
  s.vertical_bias_lp_rad_s = vertical_bias_lp_rad_s_;
  s.has_vertical_lp = has_vertical_lp_;
  s.window = window_;
  s.uncertainty = uncertainty_.state();
  return s;
}

void LayeredFilter::set_state(const LayeredState& s) {
  q_inertial_body_ = s.q_inertial_body;
  q_tilt_ = s.q_tilt;
  q_heading_ = s.q_heading;
  q_world_body_ = s.q_world_body;
  status_ = s.status;
  q_inertial_at_gyro_ = s.q_inertial_at_gyro;
  gyro_elapsed_s_ = s.gyro_elapsed_s;
  previous_omega_rad_s_ = s.previous_omega_rad_s;
  has_previous_omega_ = s.has_previous_omega;
  held_rate_ = s.held_rate;
  lost_rows_ = s.lost_rows;
  integrator_.set_previous_rate(s.integrator_previous_rate_rad_s);
  clip_bridge_.set_state(s.clip);
  clipped_ = s.clipped;
  catching_up_ = s.catching_up;
  catch_up_left_s_ = s.catch_up_left_s;
  accel_lp_.set_state(s.accel_lp);
  inv_accel_lp_norm_ = s.inv_accel_lp_norm;
  tilt_start_up_ = s.tilt_start_up;
  accel_elapsed_s_ = s.accel_elapsed_s;
  mag_elapsed_s_ = s.mag_elapsed_s;
  heading_elapsed_s_ = s.heading_elapsed_s;
  field6_sum_uT_ = s.field6_sum_uT;
  field6_readings_ = s.field6_readings;
  heading_started_ = s.heading_started;
  last_heading_steady_ = s.last_heading_steady;
  mag_init_gain_ = s.mag_init_gain;
  mag_detector_.set_state(s.mag);
  bias_.set_state(s.bias);
  gyro_lp_rad_s_ = s.gyro_lp_rad_s;
  has_gyro_lp_ = s.has_gyro_lp;
  rotation_lp_.set_state(s.rotation_lp);
  bias_world_lp_.set_state(s.bias_world_lp);
  vertical_row_lp_ = s.vertical_row_lp;
  vertical_bias_lp_rad_s_ = s.vertical_bias_lp_rad_s;
  has_vertical_lp_ = s.has_vertical_lp;
  window_ = s.window;
  uncertainty_.set_state(s.uncertainty);
}

void LayeredFilter::update_coefficients(double dt_s) {
  if (!(dt_s > 0.0)) return;
  if (catching_up_) {
    if (dt_s != coeffs_.catch_up_dt_s) {
      coeffs_.catch_up_dt_s = dt_s;
      coeffs_.catch_up = butterworth_coefficients(tilt_catch_up_tau_s(params_), dt_s);
    }
    return;
  }
  if (dt_s == coeffs_.accel_dt_s) return;
  coeffs_.accel_dt_s = dt_s;
  coeffs_.accel = butterworth_coefficients(params_.accel_tau_s, dt_s);
}

std::optional<Eigen::Vector2d> LayeredFilter::correct_tilt(const Vec3& accel, double dt_s) {
  const Vec3 accel_inertial = q_inertial_body_ * accel;
  const Vec3& lp =
      accel_lp_.update(accel_inertial, dt_s, params_.accel_tau_s, catching_up_ ? coeffs_.catch_up : coeffs_.accel);
  // ‖q_tilt lp‖ = ‖lp‖: the norm is taken before the rotation, beside it rather than after it on
  // the chain from one q_tilt to the next.
  const double n2 = lp.squaredNorm();
  if (!(n2 > 0.0)) return std::nullopt;
  Vec3 up = q_tilt_ * lp;
  // 1/‖lp‖ by one Newton step r ← r (3 − n² r²)/2 from the previous sample's value: the low-passed
  // norm barely moves between samples, and the step's relative error is 1.5 ε² for a start ε off.
  // Exact (a sqrt and a division) when the start is not close.
  double r = inv_accel_lp_norm_;
  const double e = n2 * r * r - 1.0;
  if (std::abs(e) < 1e-3) r *= 1.0 - 0.5 * e;
  else r = 1.0 / std::sqrt(n2);
  inv_accel_lp_norm_ = r;
  up *= r;
  if (dt_s != coeffs_.uncertainty_tilt_dt_s) {
    coeffs_.uncertainty_tilt_dt_s = dt_s;
    coeffs_.uncertainty_tilt_alpha = -std::expm1(-dt_s / params_.accel_tau_s);
    coeffs_.uncertainty_catch_up_alpha = -std::expm1(-dt_s / tilt_catch_up_tau_s(params_));
    coeffs_.uncertainty_tilt_residual_alpha = -std::expm1(-dt_s / kResidualTau_s);
  }
  // The reading's angle from the low-passed vertical, squared: |(a − lp) × lp|² / |lp|⁴ (a cross
  // product in the inertial frame, cheaper than turning the reading into the world).
  const double r2 = r * r;
  const double angle2 = (accel_inertial - lp).cross(lp).squaredNorm() * r2 * r2;
  tilt_start_up_.elapsed_s += dt_s;
  tilt_start_up_.angle_sum_rad2 += 0.5 * angle2;
  ++tilt_start_up_.readings;
  uncertainty_.correct_tilt(catching_up_ ? coeffs_.uncertainty_catch_up_alpha : coeffs_.uncertainty_tilt_alpha,
                            angle2, coeffs_.uncertainty_tilt_residual_alpha);
  // Shortest rotation taking `up` to +z: axis up × ẑ = (u_y, −u_x, 0), angle acos(u_z), so
  // w = cos(θ/2) = √((1 + u_z)/2) and the vector part is sin(θ/2) / sin θ · axis = axis / (2w).
  // With s² = u_x² + u_y² = sin²θ, w = √(1 − s²/4 − …); in the steady state s² is tiny and the
  // series w ≈ 1 − s²/8, 1/(2w) ≈ (1 + s²/8)/2 (unit to O(s⁴ ≈ 1e-16)) saves a sqrt and a division.
  const double s2 = up.x() * up.x() + up.y() * up.y();
  // correction is unit by construction (w² + (u_x² + u_y²)/(4w²) = 1 for a unit `up`).
  if (s2 < 1e-8 && up.z() > 0.0) {
    const double h = 0.5 * (1.0 + 0.125 * s2);
    q_tilt_ = horizontal_times(1.0 - 0.125 * s2, up.y() * h, -up.x() * h, q_tilt_);
  } else if (const double w = std::sqrt(0.5 * (1.0 + up.z())); w > 1e-6) {
    const double h = 0.5 / w;
    q_tilt_ = horizontal_times(w, up.y() * h, -up.x() * h, q_tilt_);
  } else {
    q_tilt_ = horizontal_times(0.0, 1.0, 0.0, q_tilt_);  // upside down: any horizontal axis will do
  }
  // sin θ · axis: the rotation vector for the small steps that matter to the bias.
  return Eigen::Vector2d(up.y(), -up.x());
}

std::optional<double> LayeredFilter::correct_heading(const Vec3& m6, double dt_s) {
  const double n2 = m6.squaredNorm();
  if (!(n2 > 0.0)) return std::nullopt;
  // The field in the full world frame: q_heading is (cos δ/2, 0, 0, sin δ/2).
  const double c = q_heading_.w() * q_heading_.w() - q_heading_.z() * q_heading_.z();
  const double s = 2.0 * q_heading_.w() * q_heading_.z();
  const double east = c * m6.x() - s * m6.y();
  const double north = s * m6.x() + c * m6.y();
  // Near north (|east| < north / 2, the steady state) one division serves both the dip's sine and
  // the azimuth's tangent: inv = 1 / (‖m‖ · north).
  const bool near_north = north > 0.0 && std::abs(east) < 0.5 * north;
  const double norm = std::sqrt(n2);
  const double inv = 1.0 / (near_north ? norm * north : norm);
  double factor = 1.0;
  if (params_.mag_rejection) {
    const double sin_dip = -m6.z() * (near_north ? north * inv : inv);
    factor = mag_detector_.update(norm, sin_dip, gyro_lp_rad_s_.squaredNorm(), dt_s);
    if (mag_detector_.disturbed()) status_ |= kStatusMagDisturbed;
  }
  if (factor == 0.0 && mag_init_gain_ == 0.0) return std::nullopt;
  if (!(east * east + north * north > 1e-6 * n2)) return std::nullopt;  // field vertical
  // Azimuth of the field east of north; turning the world by it about +z brings it back to north.
  // Near north atan by its series to x⁵ (error < 1e-3 rad at the edge, far less near zero where
  // the filter settles); atan2 otherwise.
  double error_rad;
  if (near_north) {
    const double x = east * norm * inv;
    const double x2 = x * x;
    error_rad = x * (1.0 - x2 * (1.0 / 3.0 - x2 * 0.2));
  } else {
    error_rad = std::atan2(east, north);
  }
  // Catching up after a clip: the time constant is heading_catch_up_tau_s() (layered_filter.hpp).
  double k = (catching_up_ ? -std::expm1(-dt_s / heading_catch_up_tau_s(params_)) : coeffs_.mag_gain) * factor;
  const bool steady = mag_init_gain_ == 0.0 && factor == 1.0;
  if (mag_init_gain_ > 0.0) {
    // The first N readings are averaged (gain 1/N) until that is weaker than the steady gain. After
    // a clip (catching up) only undisturbed readings are: the heading was known before it.
    if (k < mag_init_gain_) k = mag_init_gain_;
    mag_init_gain_ = mag_init_gain_ / (mag_init_gain_ + 1.0);
    if (mag_init_gain_ * params_.mag_tau_s < dt_s) mag_init_gain_ = 0.0;
  }
  const double angle_rad = k * error_rad;
  if (k > 0.0) {
    if (dt_s != coeffs_.uncertainty_heading_dt_s) {
      coeffs_.uncertainty_heading_dt_s = dt_s;
      coeffs_.uncertainty_heading_residual_alpha = -std::expm1(-dt_s / kResidualTau_s);
    }
    uncertainty_.correct_heading(std::min(k, 1.0), error_rad, coeffs_.uncertainty_heading_residual_alpha,
                                 std::sqrt(east * east + north * north), m6.z());
  }
  const double half = 0.5 * angle_rad;
  // The step is tiny except at start-up: there cos by its series (unit to O(half⁶)); the exact
  // rotation costs a sin and cos only at start-up.
  const double h2 = half * half;
  const Quat step = h2 < 1e-6 ? Quat(1.0 - 0.5 * h2 * (1.0 + 0.25 * h2), 0.0, 0.0, half)
                              : Quat(std::cos(half), 0.0, 0.0, std::sin(half));
  q_heading_ = step * q_heading_;
  if (!steady) return std::nullopt;
  return angle_rad;
}

void LayeredFilter::update_bias(const Mat3& r6) {
  const BiasWindow w = window_;
  window_ = BiasWindow{};
  const double t = w.duration_s;
  if (!(t > 0.0)) return;
  if (t != coeffs_.window_s) {
    coeffs_.window_s = t;
    coeffs_.window = butterworth_coefficients(params_.accel_tau_s, t);
    coeffs_.window_heading_alpha = -std::expm1(-t / params_.mag_tau_s);
  }
  bias_.predict(t);
  // The model filters run in every window, so their history is current when motion resumes.
  const Vec3 rb = r6 * bias_.bias_rad_s();
  const Eigen::Vector2d& rb_lp =
      bias_world_lp_.update(Eigen::Vector2d(rb.x(), rb.y()), t, params_.accel_tau_s, coeffs_.window);
  const Eigen::Matrix<double, 9, 1>& r_lp = rotation_lp_.update(
      Eigen::Map<const Eigen::Matrix<double, 9, 1>>(r6.data()), t, params_.accel_tau_s, coeffs_.window);
  const Vec3 vertical_row = r6.row(2).transpose();
  if (!has_vertical_lp_) {
    vertical_row_lp_ = vertical_row;
    vertical_bias_lp_rad_s_ = rb.z();
    has_vertical_lp_ = true;
  } else {
    vertical_row_lp_ += coeffs_.window_heading_alpha * (vertical_row - vertical_row_lp_);
    vertical_bias_lp_rad_s_ += coeffs_.window_heading_alpha * (rb.z() - vertical_bias_lp_rad_s_);
  }

  if (w.rest) {
    if (params_.rest_bias) bias_.update_at_rest(gyro_lp_rad_s_);
    return;
  }
  if (!w.motion || !params_.motion_bias) return;
  // A residual bias b turns the frame at R b; the layers cancelled a filtered version of it, so
  // the measurement of LP(R) b is minus their correction rate plus LP(R b̂).
  Mat3 h = Eigen::Map<const Mat3>(r_lp.data());
  Vec3 y(-w.tilt_rad.x() / t + rb_lp.x(), -w.tilt_rad.y() / t + rb_lp.y(), 0.0);
  const bool vertical_measured = params_.heading_bias && w.heading && w.heading_corrections > 0;
  if (vertical_measured) {
    h.row(2) = vertical_row_lp_.transpose();
    y.z() = -w.heading_rad / t + vertical_bias_lp_rad_s_;
  }
  bias_.update_in_motion(y, h, vertical_measured, tilt_start_up_.bias_variance_rad2_s2());
}

void LayeredFilter::update(const FilterStep& step) {
  status_ = 0;
  const double dt = step.dt_s;
  const Vec3 omega_rad_s = step.omega_body_rad_s - bias_.bias_rad_s();
  const double gyro_span_s = gyro_elapsed_s_ + dt;  // the time the gyro reading covers
  const Quat q_before_step = q_inertial_at_gyro_;  // at the previous new gyro reading
  propagate(omega_rad_s, dt, step.gyro_held, step.long_step, step.reading_dt_s);
  uncertainty_.propagate(dt);
  // A clip: while it is open the inertial layer turns by the bridge's guess of what the rail hides
  // as well as by the readings; when the clip closes the rotation the rail hid is measured
  // (clip_bridge.hpp) and laid along the path the body took through it in place of the guess, and
  // the layers then catch up on what the bridge did not get right (start_catch_up). The readings
  // during the clip keep correcting: holding them back until the bridge is laid was far worse on
  // the simulator's truth, and with the guess in the path they correct an orientation that is off
  // by the guess's error rather than by all the rail hides.
  if (!step.gyro_held) {
    const bool was_clipped = clip_bridge_.active();
    const ClipBridgeUpdate bridged =
        clip_bridge_.update(omega_rad_s, gyro_span_s, step.gyro_clipped_axes, q_before_step, q_inertial_body_);
    if (was_clipped || step.gyro_clipped_axes != 0) {
      q_inertial_body_ = bridged.q_inertial_body;
      q_inertial_at_gyro_ = q_inertial_body_;
    }
    clipped_ = clip_bridge_.active();
    if (was_clipped && !clipped_) start_catch_up();
  }
  // Every reading stands for the time since the previous reading of its sensor: a slower sensor
  // (held rows) or a skipped one corrects with the coefficients of that time, so the time constants
  // hold in seconds.
  const Vec3* accel_in = step.accel_m_s2;
  const Vec3* mag_in = step.mag_uT;
  // After lost rows (a long step) this row's readings stand for one nominal interval.
  accel_elapsed_s_ += step.readings_dt_s();
  mag_elapsed_s_ += step.readings_dt_s();
  const double accel_span_s = accel_elapsed_s_;
  const double mag_span_s = mag_elapsed_s_;
  if (accel_in) {
    accel_elapsed_s_ = 0.0;
    update_coefficients(accel_span_s);
  }
  if (mag_in) mag_elapsed_s_ = 0.0;
  // Interval-mean readings of the accelerometer and magnetometer belong to the middle of the gyro
  // interval that just ended (LayeredParams::midpoint_readings): they are turned back by half the
  // step, exp(−ω Δt/2), to second order, v + θ × v + ½ θ × (θ × v) with θ = −ω Δt/2 (|θ| < 0.05
  // rad below 25 rad/s at 250 Hz, where the first term left out is below 3e-5 of |v|).
  // A reading's interval is its sensor's: the time since that sensor's previous reading.
  const bool to_midpoint = params_.midpoint_readings && params_.rates_are_interval_means;
  const auto at_midpoint = [&omega_rad_s](const Vec3& v, double span_s) -> Vec3 {
    const Vec3 theta_rad = (-0.5 * span_s) * omega_rad_s;
    const Vec3 t = theta_rad.cross(v);
    return v + t + 0.5 * theta_rad.cross(t);
  };
  if (!has_gyro_lp_) {
    gyro_lp_rad_s_ = step.omega_body_rad_s;
    has_gyro_lp_ = true;
  } else if (!step.gyro_held && gyro_span_s > 0.0) {
    if (gyro_span_s != coeffs_.rest_gyro_dt_s) {
      coeffs_.rest_gyro_dt_s = gyro_span_s;
      coeffs_.rest_gyro_alpha = -std::expm1(-gyro_span_s / params_.rest_gyro_tau_s);
    }
    gyro_lp_rad_s_ += coeffs_.rest_gyro_alpha * (step.omega_body_rad_s - gyro_lp_rad_s_);
  }

  std::optional<Eigen::Vector2d> tilt_rad;
  if (accel_in) {
    tilt_rad = correct_tilt(to_midpoint ? at_midpoint(*accel_in, accel_span_s) : *accel_in, accel_span_s);
  } else if (!step.accel_held) {
    status_ |= kStatusAccelRejected;
  }
  const Quat q6 = q_tilt_ * q_inertial_body_;
  // The heading layer runs once per heading_period_s (its time constant is seconds), with the gain
  // of the time since its last run. That time counts every gyro step, with or without a reading,
  // so a magnetometer slower than the gyro (one sample in five) corrects with the gain of all the
  // time its reading stands for: τ = mag_tau_s in seconds at any field rate. The field it corrects
  // with is the mean of the readings since its last run, in the 6D world frame (where the field
  // stands still while the body turns): one reading in twenty at 1 kHz carried that rate's noise
  // into the disturbance detector, which on the simulated wobble at 1 kHz never found the field
  // undisturbed (heading 5.8° RMSE against 0.64° at 100 Hz).
  heading_elapsed_s_ += dt;
  std::optional<double> heading_rad;
  bool heading_steady = false;
  if (!mag_in) {
    // Between readings the layer is as steady as its last correction, until the field is silent.
    heading_steady = last_heading_steady_ && heading_elapsed_s_ < kMagSilence_s;
  } else {
    field6_sum_uT_ += q6 * (to_midpoint ? at_midpoint(*mag_in, mag_span_s) : *mag_in);
    ++field6_readings_;
    if (heading_elapsed_s_ >= params_.heading_period_s || !heading_started_) {
      const double dt_heading = heading_elapsed_s_;
      heading_elapsed_s_ = 0.0;
      heading_started_ = true;
      if (dt_heading != coeffs_.heading_dt_s && dt_heading > 0.0) {
        coeffs_.heading_dt_s = dt_heading;
        coeffs_.mag_gain = -std::expm1(-dt_heading / params_.mag_tau_s);
      }
      const Vec3 field6_uT = field6_sum_uT_ / static_cast<double>(field6_readings_);
      field6_sum_uT_.setZero();
      field6_readings_ = 0;
      heading_rad = correct_heading(field6_uT, dt_heading);
      last_heading_steady_ = heading_rad.has_value();
    } else if (mag_detector_.disturbed()) {
      status_ |= kStatusMagDisturbed;
    }
    heading_steady = last_heading_steady_;
  }

  if (dt > 0.0) {
    BiasWindow& w = window_;
    w.duration_s += dt;
    w.rest = w.rest && step.at_rest;
    // A clip and the catch-up after it correct what the gyro missed, not a bias.
    const bool gyro_trusted = !clipped_;
    w.motion = w.motion && !step.at_rest && (tilt_rad.has_value() || step.accel_held) && gyro_trusted;
    w.heading = w.heading && heading_steady && gyro_trusted;
    if (tilt_rad) w.tilt_rad += *tilt_rad;
    if (heading_rad) {
      w.heading_rad += *heading_rad;
      ++w.heading_corrections;
    }
    // A window with a steady heading layer but no correction in it yet waits for the next reading
    // (a field slower than the window): one correction covers the time since the previous one, so
    // only a window that holds it measures the layer's correction rate. At the default rates a
    // window holds two or more corrections and never waits.
    const bool await_heading = w.heading && w.heading_corrections == 0;
    if (w.duration_s >= params_.bias_window_s && !await_heading) {
      const Mat3 r6 = q6.toRotationMatrix();
      update_bias(r6);
      uncertainty_.set_bias_covariance(bias_.state().covariance, r6);
      // Unit products drift from unit length only by rounding; once per window is plenty.
      q_inertial_body_.normalize();
      q_inertial_at_gyro_.normalize();
      q_tilt_.normalize();
      q_heading_.normalize();
    }
  }

  q_world_body_ = vertical_times(q_heading_, q6);
  if (params_.output_lead_s) {
    q_world_body_ = (q_world_body_ * exp_rotation_vector_fast(omega_rad_s * *params_.output_lead_s)).normalized();
  }
  // Start-up lasts while the accelerometer low-pass is still averaging (a device without an
  // accelerometer has no tilt start-up to wait for).
  const bool settled = accel_lp_.settled(params_.accel_tau_s);
  if (catching_up_) {
    catch_up_left_s_ -= dt;
    if (catch_up_left_s_ <= 0.0) catching_up_ = false;
  }
  if (step.accel_m_s2 && !settled && !catching_up_) status_ |= kStatusInitializing;
}

}  // namespace imud::fusion
