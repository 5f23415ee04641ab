#include "imud/fusion/complementary_filter.hpp"

#include "imud/fusion/estimate.hpp"
#include "imud/fusion/imu_sample.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace imud::fusion {

ComplementaryFilter::ComplementaryFilter(const ComplementaryParams& params)
    : params_(params), integrator_(params.integrator) {
  if (params_.accel_rejection_m_s2) {
    const double lo = std::max(0.0, kStandardGravity_m_s2 - *params_.accel_rejection_m_s2);
    const double hi = kStandardGravity_m_s2 + *params_.accel_rejection_m_s2;
    accel_norm_low2_ = lo * lo;
    accel_norm_high2_ = hi * hi;
  } else {
    accel_norm_low2_ = 0.0;
    accel_norm_high2_ = std::numeric_limits<double>::infinity();
  }
  integral_gain_per_s2_ = params_.integral_gain_per_s2.value_or(0.0);
}

void ComplementaryFilter::initialize(const Quat& q_world_body) {
  state_ = ComplementaryState{};
  state_.q_world_body = q_world_body.normalized();
  state_.q_at_gyro = state_.q_world_body;
  clip_.reset();
  integrator_.reset();
}

void ComplementaryFilter::restart_after_gap() {
  state_.time_since_start_s = 0.0;
  state_.since_mag_s = 0.0;  // the time in the gap was not observed: no reading stands for it
  state_.since_accel_s = 0.0;
  state_.has_mag_lp = false;  // the device may have turned into another field in the gap
  state_.q_at_gyro = state_.q_world_body;
  state_.gyro_elapsed_s = 0.0;
  state_.held_rate.reset();  // no line across the gap
  state_.lost_rows.open = false;
  integrator_.reset();
}

double ComplementaryFilter::heading_error(const Vec3& mag_body, const Vec3& up_body,
                                          const Vec3& mag_world, bool in_startup, double interval_s) {
  const double norm2 = mag_body.squaredNorm();
  if (!(norm2 > 0.0)) return 0.0;
  const double norm = std::sqrt(norm2);
  // sin(dip): the dip angle is only needed as an angle while the reference is being averaged; the
  // tolerance test compares sines against bounds precomputed from the reference (sin is monotonic
  // on [−π/2, π/2]), so the steady state needs no asin.
  const double sin_dip = std::clamp(-mag_body.dot(up_body) / norm, -1.0, 1.0);
  ComplementaryState& s = state_;
  if (!s.has_mag_lp || !(interval_s > 0.0)) {
    s.mag_norm_lp_uT = norm;
    s.mag_sin_dip_lp = sin_dip;
    s.has_mag_lp = true;
  } else {
    if (interval_s != cached_mag_interval_s_) {
      cached_mag_interval_s_ = interval_s;
      cached_mag_alpha_ = -std::expm1(-interval_s / kMagTestLowpass_s);
    }
    s.mag_norm_lp_uT += cached_mag_alpha_ * (norm - s.mag_norm_lp_uT);
    s.mag_sin_dip_lp += cached_mag_alpha_ * (sin_dip - s.mag_sin_dip_lp);
  }
  if (in_startup || !s.has_mag_reference) {
    // The reference is the mean field of the start-up phase.
    const double dip = std::asin(sin_dip);
    s.mag_startup_weight += 1.0;
    const double w = 1.0 / s.mag_startup_weight;
    s.mag_reference_norm_uT += w * (norm - s.mag_reference_norm_uT);
    s.mag_reference_dip_rad += w * (dip - s.mag_reference_dip_rad);
    s.has_mag_reference = true;
    dip_bounds_for_reference_rad_ = std::numeric_limits<double>::quiet_NaN();  // stale now
  } else {
    const bool norm_bad = params_.mag_norm_tolerance_uT &&
                          std::abs(s.mag_norm_lp_uT - s.mag_reference_norm_uT) > *params_.mag_norm_tolerance_uT;
    bool dip_bad = false;
    if (params_.mag_dip_tolerance_rad) {
      if (s.mag_reference_dip_rad != dip_bounds_for_reference_rad_) {  // also after set_state()
        constexpr double kHalfPi = 1.5707963267948966;
        const double tol = *params_.mag_dip_tolerance_rad;
        dip_bounds_for_reference_rad_ = s.mag_reference_dip_rad;
        sin_dip_low_ = std::sin(std::max(-kHalfPi, s.mag_reference_dip_rad - tol));
        sin_dip_high_ = std::sin(std::min(kHalfPi, s.mag_reference_dip_rad + tol));
      }
      dip_bad = s.mag_sin_dip_lp < sin_dip_low_ || s.mag_sin_dip_lp > sin_dip_high_;
    }
    if (norm_bad || dip_bad) {
      status_ |= kStatusMagDisturbed;
      return 0.0;
    }
  }
  // Only the field's horizontal part in the world frame matters for heading.
  const double horizontal2 = mag_world.x() * mag_world.x() + mag_world.y() * mag_world.y();
  if (!(horizontal2 > 1e-6 * norm2)) return 0.0;
  // sin of the angle from north (+y) to the field, positive when the field points east of north;
  // turning about +z by that much brings it back to north.
  return mag_world.x() / std::sqrt(horizontal2);
}

void ComplementaryFilter::update(const FilterStep& step) {
  status_ = 0;
  ComplementaryState& s = state_;
  const bool in_startup = s.time_since_start_s < params_.startup_s;
  const double gain_factor = in_startup ? params_.startup_gain_factor : 1.0;
  // R(q) once: its rows are the world axes in body coordinates, so up_body is the third row, world
  // vectors are R v_body and body vectors Rᵀ v_world, cheaper than three quaternion rotations.
  const Mat3 R = s.q_world_body.toRotationMatrix();
  const Vec3 up_body = R.row(2).transpose();

  Vec3 error_accel = Vec3::Zero();
  bool accel_used = false;
  // An accelerometer reading stands for the time since the previous one, as a field reading does
  // below: a slower accelerometer (held rows) low-passes and corrects per second, not per row.
  // After lost rows (a long step) this row's readings stand for one nominal interval.
  const double reading_dt_s = step.readings_dt_s();
  s.since_accel_s += reading_dt_s;
  double accel_scale = 1.0;
  double accel_interval_s = step.dt_s;
  if (step.accel_m_s2) {
    accel_interval_s = s.since_accel_s;
    s.since_accel_s = 0.0;
    if (step.dt_s > 0.0 && accel_interval_s != step.dt_s) {
      const double gain_per_s = gain_factor * params_.accel_gain_per_s;
      accel_scale = (gain_per_s * accel_interval_s > 1.0 ? 1.0 / gain_per_s : accel_interval_s) / step.dt_s;
    }
  }
  if (step.accel_m_s2) {
    const Vec3& a = *step.accel_m_s2;
    const double n2 = a.squaredNorm();
    const bool norm_ok = n2 >= accel_norm_low2_ && n2 <= accel_norm_high2_ && n2 > 0.0;
    if (params_.accel_lowpass_tau_s && n2 > 0.0) {
      // Every reading goes into the low-pass, also those the rejection keeps from correcting:
      // kinetic acceleration averages out only over all samples of a movement (it integrates to the
      // velocity change). Filtering only the readings near 1 g kept a biased subset, the slow parts
      // of the motion and readings near −1 g (a norm test cannot see the direction), and pulled
      // the filter away from gravity (BROAD trial 16: 80° with a 5 m/s² rejection).
      const Vec3 a_world = R * a;
      if (!s.has_accel_lp || in_startup) {
        // Raw readings during start-up: the low-pass would otherwise remember the wrong start.
        s.accel_world_lp_m_s2 = a_world;
        s.has_accel_lp = true;
      } else {
        if (accel_interval_s != cached_dt_s_) {
          cached_dt_s_ = accel_interval_s;
          cached_alpha_ = -std::expm1(-accel_interval_s / *params_.accel_lowpass_tau_s);
        }
        s.accel_world_lp_m_s2 += cached_alpha_ * (a_world - s.accel_world_lp_m_s2);
      }
    }
    if (norm_ok) {
      if (params_.accel_lowpass_tau_s) {
        // e = â × v̂ in the body is Rᵀ (R â × ẑ), with the filtered world reading for R â:
        // (l × ẑ) / ‖l‖ = (l_y, −l_x, 0) / ‖l‖.
        const Vec3& lp = s.accel_world_lp_m_s2;
        const double inv_norm = 1.0 / std::sqrt(lp.squaredNorm());
        error_accel = (lp.y() * inv_norm) * R.row(0).transpose() - (lp.x() * inv_norm) * R.row(1).transpose();
      } else {
        error_accel = (a * (1.0 / std::sqrt(n2))).cross(up_body);
      }
      accel_used = true;
    } else {
      status_ |= kStatusAccelRejected;
    }
  } else if (!step.accel_held) {
    status_ |= kStatusAccelRejected;
  }
  error_accel *= accel_scale;  // exact (× 1) when every sample has a reading

  // A magnetometer reading stands for the time since the previous one: applied within this gyro
  // step, its heading correction is scaled by that time over dt (1 when every sample has a
  // reading), so the heading converges at mag_gain_per_s per second whatever the field's rate. At
  // most the whole error in one step, however long the field was away.
  s.since_mag_s += reading_dt_s;
  double error_heading = 0.0;
  double heading_scale = 1.0;
  if (step.mag_uT) {
    const double mag_interval_s = s.since_mag_s;
    s.since_mag_s = 0.0;
    if (step.dt_s > 0.0 && mag_interval_s != step.dt_s) {
      const double gain_per_s = gain_factor * params_.mag_gain_per_s;
      heading_scale = (gain_per_s * mag_interval_s > 1.0 ? 1.0 / gain_per_s : mag_interval_s) / step.dt_s;
    }
    error_heading = heading_error(*step.mag_uT, up_body, R * *step.mag_uT, in_startup, mag_interval_s);
    if (status_ & kStatusMagDisturbed) {
      s.mag_rejected_s += mag_interval_s;
      if (params_.mag_reacquire_s && s.mag_rejected_s >= *params_.mag_reacquire_s) {
        s.has_mag_reference = false;  // the next reading becomes the reference
        s.mag_startup_weight = 0.0;
        s.mag_rejected_s = 0.0;
      }
    } else {
      s.mag_rejected_s = 0.0;
    }
  }

  error_heading *= heading_scale;  // exact (× 1) when every sample has a reading

  Vec3 correction = gain_factor * params_.accel_gain_per_s * error_accel;
  if (error_heading != 0.0)
    correction += (gain_factor * params_.mag_gain_per_s * error_heading) * up_body;

  if (!in_startup && integral_gain_per_s2_ > 0.0 && step.dt_s > 0.0 && accel_used) {
    const Vec3 error_total = error_accel + error_heading * up_body;
    s.integral_rad_s = (s.integral_rad_s + integral_gain_per_s2_ * step.dt_s * error_total)
                           .cwiseMax(-params_.integral_limit_rad_s)
                           .cwiseMin(params_.integral_limit_rad_s);
  }

  // The gyro's rate (bias-corrected by the integral term) and the corrections' rate, which stand
  // for different times on a held row: the corrections for this row, the gyro for the time since
  // its last new reading.
  const Vec3 gyro_rad_s = step.omega_body_rad_s + s.integral_rad_s;
  const bool interval_means = params_.integrator == IntegratorKind::exponential;
  s.gyro_elapsed_s += step.dt_s;
  if (step.gyro_held) {
    if (step.dt_s > 0.0) {
      s.q_at_gyro = (s.q_at_gyro * exp_rotation_vector(correction * step.dt_s)).normalized();
      s.time_since_start_s += step.dt_s;
    }
    // Interval means (the exponential integrator): along the rate's line through the last two
    // readings (HeldRateLine); instantaneous readings: the last one.
    const Vec3 rotation_rad =
        interval_means ? s.held_rate.rotation_rad(gyro_rad_s, s.gyro_elapsed_s) : Vec3(gyro_rad_s * s.gyro_elapsed_s);
    s.q_world_body = (s.q_at_gyro * exp_rotation_vector(rotation_rad)).normalized();
  } else {
    const double gyro_dt_s = s.gyro_elapsed_s;
    s.gyro_elapsed_s = 0.0;
    const Quat q_before = s.q_at_gyro;
    if (gyro_dt_s > 0.0) {
      // ω_gyro Δt_gyro + correction Δt over the gyro's interval (exactly ω + correction when every
      // row is new).
      const Vec3 omega = step.dt_s == gyro_dt_s ? Vec3(gyro_rad_s + correction)
                                                : Vec3(gyro_rad_s + correction * (step.dt_s / gyro_dt_s));
      if (step.long_step && s.has_last_gyro) {
        // Rows lost: the gyro's rate bridged from the readings at the step's two ends
        // (bridge_lost_rows), then this row's corrections.
        s.q_at_gyro = bridge_lost_rows(s.q_at_gyro, s.last_gyro_rad_s, s.held_rate, gyro_rad_s, gyro_dt_s,
                                       step.reading_dt_s, &s.lost_rows);
        s.q_at_gyro = (s.q_at_gyro * exp_rotation_vector(correction * step.dt_s)).normalized();
        integrator_.set_previous_rate(omega);
      } else {
        s.q_at_gyro = integrator_.step(s.q_at_gyro, omega, gyro_dt_s);
        if (s.lost_rows.open)
          s.q_at_gyro = close_lost_rows_bridge(s.lost_rows, s.q_at_gyro, omega * gyro_dt_s, gyro_rad_s, gyro_dt_s);
      }
      s.time_since_start_s += step.dt_s;
    } else {
      integrator_.set_previous_rate(Vec3(gyro_rad_s + correction));
    }
    if (interval_means) s.held_rate.new_reading(gyro_rad_s, s.has_last_gyro ? &s.last_gyro_rad_s : nullptr, gyro_dt_s, step.long_step);
    s.last_gyro_rad_s = gyro_rad_s;
    s.has_last_gyro = true;
    const bool was_clipped = clip_.active();
    const ClipBridgeUpdate bridged = clip_.update(gyro_rad_s, gyro_dt_s, step.gyro_clipped_axes, q_before, s.q_at_gyro);
    if (was_clipped || step.gyro_clipped_axes != 0) s.q_at_gyro = bridged.q_inertial_body;
    s.q_world_body = s.q_at_gyro;
  }
  if (in_startup) status_ |= kStatusInitializing;
}

}  // namespace imud::fusion
