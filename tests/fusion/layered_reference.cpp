#include "layered_reference.hpp"

#include "imud/fusion/estimate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace imud::fusion::reference {

namespace {
/// Obvious form: the exact exponential map through an angle and an axis (Eigen::AngleAxisd), where
/// the fast filter uses exp_rotation_vector_fast (a Taylor series of cos and sinc below 0.1 rad).
Quat exp_exact(const Vec3& rotvec_rad) {
  const double angle_rad = rotvec_rad.norm();
  if (angle_rad == 0.0) return Quat::Identity();
  return Quat(Eigen::AngleAxisd(angle_rad, rotvec_rad / angle_rad));
}

/// Obvious form: 1 − exp(−Δt/τ), the first-order filter's gain as the textbook writes it (the fast
/// filter uses −expm1, cached per interval).
double first_order_gain(double dt_s, double tau_s) { return 1.0 - std::exp(-dt_s / tau_s); }
}  // namespace

ReferenceLayeredFilter::ReferenceLayeredFilter(const LayeredParams& params, const ReferenceApproximations& approximations)
    : params_(params), approximations_(approximations), mag_detector_(params.mag), bias_(params.bias) {
  if (!params.rates_are_interval_means)
    throw std::invalid_argument("the reference layered filter reads gyro samples as interval means only");
}

void ReferenceLayeredFilter::initialize(const Quat& q_world_body) {
  q_inertial_body_ = q_world_body.normalized();
  q_tilt_ = Quat::Identity();
  q_heading_ = Quat::Identity();
  q_world_body_ = q_inertial_body_;
  q_inertial_at_gyro_ = q_inertial_body_;
  gyro_elapsed_s_ = 0.0;
  has_previous_omega_ = false;
  rate_before_rad_s_.reset();
  lost_rows_ = LostRowsBridge{};
  last_reading_dt_s_ = 0.0;
  clip_bridge_.reset();
  clipped_ = false;
  catching_up_ = false;
  accel_lp_.reset();
  accel_elapsed_s_ = 0.0;
  tilt_elapsed_s_ = 0.0;
  tilt_angle2_sum_rad2_ = 0.0;
  tilt_readings_ = 0;
  mag_elapsed_s_ = 0.0;
  heading_elapsed_s_ = 0.0;
  field6_sum_uT_.setZero();
  field6_readings_ = 0;
  heading_started_ = false;
  last_heading_steady_ = false;
  mag_init_gain_ = 1.0;
  mag_detector_.reset();
  bias_.reset();
  has_gyro_lp_ = false;
  rotation_lp_.reset();
  bias_world_lp_.reset();
  has_vertical_lp_ = false;
  window_ = LayeredBiasWindow{};
}

void ReferenceLayeredFilter::restart_after_gap() {
  has_previous_omega_ = false;
  rate_before_rad_s_.reset();
  lost_rows_ = LostRowsBridge{};
  last_reading_dt_s_ = 0.0;
  q_inertial_at_gyro_ = q_inertial_body_;
  gyro_elapsed_s_ = 0.0;
}

void ReferenceLayeredFilter::propagate(const Vec3& omega, double row_dt_s, bool held, bool long_step, double reading_dt_s) {
  gyro_elapsed_s_ += row_dt_s;
  if (held) {
    // A held row: the rate on the line through the last two interval means (at their intervals'
    // middles), at the middle of the time since the last reading, as in the fast filter.
    if (gyro_elapsed_s_ > 0.0) {
      // The line reaches one of the last reading's intervals ahead; beyond it, the reading's own rate.
      const double along_line_s = rate_before_rad_s_ ? std::min(gyro_elapsed_s_, last_reading_dt_s_) : 0.0;
      Vec3 rate_rad_s = omega;
      if (rate_before_rad_s_) {
        // Times from the last reading: its interval's middle, the one before's, the prediction's.
        const double t_last_s = -0.5 * last_reading_dt_s_;
        const double t_before_s = -last_reading_dt_s_ - 0.5 * before_reading_dt_s_;
        const double t_s = 0.5 * along_line_s;
        // The two readings as they were taken (each with the bias of its time, as the fast filter).
        rate_rad_s = omega + (previous_omega_rad_s_ - *rate_before_rad_s_) * ((t_s - t_last_s) / (t_last_s - t_before_s));
      }
      const Vec3 rotation_rad = rate_rad_s * along_line_s + omega * (gyro_elapsed_s_ - along_line_s);
      q_inertial_body_ = (q_inertial_at_gyro_ * exp_exact(rotation_rad)).normalized();
    }
    return;
  }
  const double dt_s = gyro_elapsed_s_;
  gyro_elapsed_s_ = 0.0;
  q_inertial_body_ = q_inertial_at_gyro_;
  if (dt_s > 0.0 && long_step && has_previous_omega_) {
    // Lost rows: the shared bridge (integrators.hpp), given the slope from the two readings before.
    HeldRateLine before;
    if (rate_before_rad_s_) {
      before.has_slope = true;
      before.last_reading_dt_s = last_reading_dt_s_;
      before.slope_rad_s2 = (previous_omega_rad_s_ - *rate_before_rad_s_) / (0.5 * (last_reading_dt_s_ + before_reading_dt_s_));
    }
    q_inertial_body_ =
        bridge_lost_rows(q_inertial_body_, previous_omega_rad_s_, before, omega, dt_s, reading_dt_s, &lost_rows_).normalized();
  } else if (dt_s > 0.0) {
    Vec3 rotvec_rad = omega * dt_s;
    if (has_previous_omega_) rotvec_rad += (dt_s * dt_s / 12.0) * previous_omega_rad_s_.cross(omega);
    // Obvious form: normalized after every product (the fast filter once per bias window).
    q_inertial_body_ = (q_inertial_body_ * exp_exact(rotvec_rad)).normalized();
    // The shared closing of a lost-rows bridge (the Hermite in place of the parabola).
    q_inertial_body_ = close_lost_rows_bridge(lost_rows_, q_inertial_body_, rotvec_rad, omega, dt_s);
  } else {
    lost_rows_.open = false;
  }
  q_inertial_at_gyro_ = q_inertial_body_;
  // For held rows: this reading and the one before, with their intervals, when adjacent.
  rate_before_rad_s_.reset();
  if (has_previous_omega_ && dt_s > 0.0 && last_reading_dt_s_ > 0.0 && !long_step) rate_before_rad_s_ = previous_omega_rad_s_;
  before_reading_dt_s_ = last_reading_dt_s_;
  last_reading_dt_s_ = long_step ? 0.0 : dt_s;
  previous_omega_rad_s_ = omega;
  has_previous_omega_ = true;
}

std::optional<Eigen::Vector2d> ReferenceLayeredFilter::correct_tilt(const Vec3& accel, double dt_s) {
  // Obvious form: the coefficients from their formula on every reading (the fast filter caches them
  // per interval). A zero interval (the first row, a row after a gap) keeps the last positive one's,
  // which is what the fast filter's cache holds then.
  if (dt_s > 0.0) last_accel_dt_s_ = dt_s;
  const double tau_s = catching_up_ ? tilt_catch_up_tau_s(params_) : params_.accel_tau_s;
  const ButterworthCoefficients k =
      last_accel_dt_s_ > 0.0 ? butterworth_coefficients(tau_s, last_accel_dt_s_) : ButterworthCoefficients{};
  const Vec3 accel_inertial = q_inertial_body_ * accel;
  const Vec3& lp = accel_lp_.update(accel_inertial, dt_s, params_.accel_tau_s, k);
  if (!(lp.squaredNorm() > 0.0)) return std::nullopt;
  // Obvious form: the reading's part across the low-passed vertical, relative to the low-passed
  // norm (the fast filter: a cross product), half of it per horizontal axis.
  const Vec3 lp_unit = lp.normalized();
  const Vec3 across = accel_inertial - accel_inertial.dot(lp_unit) * lp_unit;
  tilt_elapsed_s_ += dt_s;
  tilt_angle2_sum_rad2_ += 0.5 * across.squaredNorm() / lp.squaredNorm();
  ++tilt_readings_;
  // Obvious form: normalized by its norm (the fast filter: one Newton step for 1/‖lp‖ from the
  // previous sample's value).
  const Vec3 up = (q_tilt_ * lp).normalized();
  // Obvious form: Eigen's shortest rotation from `up` to +z (the fast filter: the half-angle
  // formula written out with a series for w and 1/(2w) when the tilt is below 1e-4 rad, and the
  // product with a factor that has no z part written out). Upside down (up = −z) FromTwoVectors
  // picks some horizontal axis, the fast filter world x: the two differ there only.
  const Quat correction = Quat::FromTwoVectors(up, Vec3::UnitZ());
  q_tilt_ = (correction * q_tilt_).normalized();
  // What the bias sees of the correction is part of the algorithm, not a shortcut: sin θ · axis,
  // written here as the cross product up × ẑ (the fast filter writes out its components).
  const Vec3 rotvec_rad = up.cross(Vec3::UnitZ());
  return Eigen::Vector2d(rotvec_rad.x(), rotvec_rad.y());
}

std::optional<double> ReferenceLayeredFilter::correct_heading(const Vec3& m6, double dt_s) {
  const double norm_uT = m6.norm();
  if (!(norm_uT > 0.0)) return std::nullopt;
  // Obvious form: the field turned into the world by q_heading as a general rotation (the fast
  // filter writes out the rotation about z from cos δ and sin δ).
  const Vec3 m_world = q_heading_ * m6;
  double factor = 1.0;
  if (params_.mag_rejection) {
    // Obvious form: the dip's sine as −m_z / ‖m‖ (the fast filter shares one division with the
    // azimuth's tangent near north).
    factor = mag_detector_.update(norm_uT, -m_world.z() / norm_uT, gyro_lp_rad_s_.squaredNorm(), dt_s);
    if (mag_detector_.disturbed()) status_ |= kStatusMagDisturbed;
  }
  if (factor == 0.0 && mag_init_gain_ == 0.0) return std::nullopt;
  const double east = m_world.x(), north = m_world.y();
  if (!(east * east + north * north > 1e-6 * norm_uT * norm_uT)) return std::nullopt;  // field vertical
  // Obvious form: atan2 everywhere (the fast filter: atan's series to x⁵ while |east| < north/2).
  double error_rad = std::atan2(east, north);
  if (approximations_.atan_series_near_north && north > 0.0 && std::abs(east) < 0.5 * north) {
    // The fast filter's series (to tell its error apart): atan x ≈ x − x³/3 + x⁵/5.
    const double x = east / north;
    error_rad = x - std::pow(x, 3) / 3.0 + std::pow(x, 5) / 5.0;
  }
  if (dt_s > 0.0) last_heading_dt_s_ = dt_s;
  // Obvious form: the gain from its formula on every correction (the fast filter caches it). A zero
  // interval keeps the last positive one's (the fast filter's cache), the catch-up gain is as there.
  double k = (catching_up_ ? first_order_gain(dt_s, heading_catch_up_tau_s(params_))
                           : (last_heading_dt_s_ > 0.0 ? first_order_gain(last_heading_dt_s_, params_.mag_tau_s) : 0.0)) *
             factor;
  const bool steady = mag_init_gain_ == 0.0 && factor == 1.0;
  if (mag_init_gain_ > 0.0) {
    // Start-up: the first readings averaged (gain 1/N) until that is weaker than the steady gain.
    if (k < mag_init_gain_) k = mag_init_gain_;
    mag_init_gain_ = mag_init_gain_ / (mag_init_gain_ + 1.0);
    if (mag_init_gain_ * params_.mag_tau_s < dt_s) mag_init_gain_ = 0.0;
  }
  const double angle_rad = k * error_rad;
  // Obvious form: the rotation about +z through AngleAxis and a general product, normalized (the
  // fast filter: cos by its series for small steps and the product about z written out).
  q_heading_ = (Quat(Eigen::AngleAxisd(angle_rad, Vec3::UnitZ())) * q_heading_).normalized();
  if (!steady) return std::nullopt;
  return angle_rad;
}

void ReferenceLayeredFilter::update_bias(const Mat3& r6) {
  const LayeredBiasWindow w = window_;
  window_ = LayeredBiasWindow{};
  const double t = w.duration_s;
  if (!(t > 0.0)) return;
  // Obvious form: the window's coefficients from their formulas every window (the fast filter
  // caches them per window length).
  const ButterworthCoefficients k = butterworth_coefficients(params_.accel_tau_s, t);
  const double heading_alpha = first_order_gain(t, params_.mag_tau_s);
  bias_.predict(t);
  // The measurement model: R(q6) and R b̂ through the filters their measurements went through.
  const Vec3 rb = r6 * bias_.bias_rad_s();
  const Eigen::Vector2d rb_lp = bias_world_lp_.update(Eigen::Vector2d(rb.x(), rb.y()), t, params_.accel_tau_s, k);
  Eigen::Matrix<double, 9, 1> r_flat;
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row) r_flat(3 * col + row) = r6(row, col);
  const Eigen::Matrix<double, 9, 1> r_lp = rotation_lp_.update(r_flat, t, params_.accel_tau_s, k);
  const Vec3 vertical_row = r6.row(2).transpose();
  if (!has_vertical_lp_) {
    vertical_row_lp_ = vertical_row;
    vertical_bias_lp_rad_s_ = rb.z();
    has_vertical_lp_ = true;
  } else {
    vertical_row_lp_ += heading_alpha * (vertical_row - vertical_row_lp_);
    vertical_bias_lp_rad_s_ += heading_alpha * (rb.z() - vertical_bias_lp_rad_s_);
  }
  if (w.rest) {
    if (params_.rest_bias) bias_.update_at_rest(gyro_lp_rad_s_);
    return;
  }
  if (!w.motion || !params_.motion_bias) return;
  Mat3 h;
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row) h(row, col) = r_lp(3 * col + row);
  Vec3 y(-w.tilt_rad.x() / t + rb_lp.x(), -w.tilt_rad.y() / t + rb_lp.y(), 0.0);
  const bool vertical_measured = params_.heading_bias && w.heading && w.heading_corrections > 0;
  if (vertical_measured) {
    h.row(2) = vertical_row_lp_.transpose();
    y.z() = -w.heading_rad / t + vertical_bias_lp_rad_s_;
  }
  // The low-pass's start-up: the mean squared angle over the time it has run, squared.
  const double start_up_variance =
      tilt_readings_ > 0 && tilt_elapsed_s_ > 0.0
          ? (tilt_angle2_sum_rad2_ / tilt_readings_) / (tilt_elapsed_s_ * tilt_elapsed_s_)
          : 0.0;
  bias_.update_in_motion(y, h, vertical_measured, start_up_variance);
}

void ReferenceLayeredFilter::update(const FilterStep& step) {
  status_ = 0;
  const double dt = step.dt_s;
  const Vec3 omega = step.omega_body_rad_s - bias_.bias_rad_s();
  const double gyro_span_s = gyro_elapsed_s_ + dt;
  const Quat q_before_step = q_inertial_at_gyro_;
  propagate(omega, dt, step.gyro_held, step.long_step, step.reading_dt_s);
  if (!step.gyro_held) {
    const bool was_clipped = clip_bridge_.active();
    const ClipBridgeUpdate bridged =
        clip_bridge_.update(omega, gyro_span_s, step.gyro_clipped_axes, q_before_step, q_inertial_body_);
    if (was_clipped || step.gyro_clipped_axes != 0) {  // the guess inside the clip, the peak laid at its end
      q_inertial_body_ = bridged.q_inertial_body.normalized();
      q_inertial_at_gyro_ = q_inertial_body_;
    }
    clipped_ = clip_bridge_.active();
    if (was_clipped && !clipped_) {
      catch_up_left_s_ = params_.accel_tau_s;
      catching_up_ = true;
    }
  }
  accel_elapsed_s_ += step.readings_dt_s();  // after lost rows: one interval
  mag_elapsed_s_ += step.readings_dt_s();
  const double accel_span_s = accel_elapsed_s_;
  const double mag_span_s = mag_elapsed_s_;
  if (step.accel_m_s2) accel_elapsed_s_ = 0.0;
  if (step.mag_uT) mag_elapsed_s_ = 0.0;
  // Obvious form: a reading turned back to the middle of its interval by the exact rotation
  // exp(−ω Δt/2) (the fast filter: its Rodrigues expansion to second order).
  const auto at_midpoint = [&](const Vec3& v, double span_s) -> Vec3 {
    if (!params_.midpoint_readings) return v;
    const Vec3 theta_rad = -0.5 * span_s * omega;
    if (approximations_.second_order_midpoint) {
      // The fast filter's expansion, to tell its error apart from the other shortcuts': the
      // rotation matrix's series I + [θ]× + ½ [θ]×² applied to v.
      Mat3 theta_x;
      theta_x << 0.0, -theta_rad.z(), theta_rad.y(), theta_rad.z(), 0.0, -theta_rad.x(), -theta_rad.y(), theta_rad.x(), 0.0;
      return (Mat3::Identity() + theta_x + 0.5 * theta_x * theta_x) * v;
    }
    return exp_exact(theta_rad) * v;
  };
  if (!has_gyro_lp_) {
    gyro_lp_rad_s_ = step.omega_body_rad_s;
    has_gyro_lp_ = true;
  } else if (!step.gyro_held && gyro_span_s > 0.0) {
    gyro_lp_rad_s_ += first_order_gain(gyro_span_s, params_.rest_gyro_tau_s) * (step.omega_body_rad_s - gyro_lp_rad_s_);
  }

  std::optional<Eigen::Vector2d> tilt_rad;
  if (step.accel_m_s2) tilt_rad = correct_tilt(at_midpoint(*step.accel_m_s2, accel_span_s), accel_span_s);
  else if (!step.accel_held) status_ |= kStatusAccelRejected;
  const Quat q6 = (q_tilt_ * q_inertial_body_).normalized();

  heading_elapsed_s_ += dt;
  std::optional<double> heading_rad;
  bool heading_steady = false;
  if (!step.mag_uT) {
    heading_steady = last_heading_steady_ && heading_elapsed_s_ < kMagSilence_s;
  } else {
    // The mean field since the last correction, in the 6D world frame.
    field6_sum_uT_ += q6 * at_midpoint(*step.mag_uT, mag_span_s);
    ++field6_readings_;
    if (heading_elapsed_s_ >= params_.heading_period_s || !heading_started_) {
      const double dt_heading = heading_elapsed_s_;
      heading_elapsed_s_ = 0.0;
      heading_started_ = true;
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
    LayeredBiasWindow& w = window_;
    w.duration_s += dt;
    w.rest = w.rest && step.at_rest;
    w.motion = w.motion && !step.at_rest && (tilt_rad.has_value() || step.accel_held) && !clipped_;
    w.heading = w.heading && heading_steady && !clipped_;
    if (tilt_rad) w.tilt_rad += *tilt_rad;
    if (heading_rad) {
      w.heading_rad += *heading_rad;
      ++w.heading_corrections;
    }
    const bool await_heading = w.heading && w.heading_corrections == 0;
    if (w.duration_s >= params_.bias_window_s && !await_heading) update_bias(q6.toRotationMatrix());
  }

  q_world_body_ = (q_heading_ * q6).normalized();
  if (params_.output_lead_s) q_world_body_ = (q_world_body_ * exp_exact(omega * *params_.output_lead_s)).normalized();
  if (catching_up_) {
    catch_up_left_s_ -= dt;
    if (catch_up_left_s_ <= 0.0) catching_up_ = false;
  }
  if (step.accel_m_s2 && !accel_lp_.settled(params_.accel_tau_s) && !catching_up_) status_ |= kStatusInitializing;
}

}  // namespace imud::fusion::reference
