#include "imud/fusion/tracker.hpp"

#include "imud/fusion/gyro_filter.hpp"
#include "imud/fusion/layered_filter.hpp"

#include <cmath>
#include <stdexcept>

namespace imud::fusion {

std::vector<std::string> known_filter_names() { return {"layered", "complementary", "gyro"}; }

std::optional<std::string> set_latency(TrackerConfig& config, double latency_s) {
  if (!(latency_s >= 0.0)) return "must be >= 0";
  if (latency_s > kMaxLatency_s) return "must be at most " + std::to_string(kMaxLatency_s) + " s";
  if (latency_s == 0.0) {
    config.layered.output_lead_s.reset();
    return std::nullopt;
  }
  if (config.filter != "layered") return "is a setting of the layered filter, not of '" + config.filter + "'";
  config.layered.output_lead_s = latency_s;
  return std::nullopt;
}

std::optional<std::string> set_gap_threshold(TrackerConfig& config, double gap_threshold_s) {
  if (auto error = gap_threshold_error(gap_threshold_s)) return error;
  config.gap_threshold_s = gap_threshold_s;
  return std::nullopt;
}

std::unique_ptr<OrientationFilter> make_filter(const TrackerConfig& config) {
  if (config.filter == "gyro") return std::make_unique<GyroFilter>(config.integrator);
  if (config.filter == "complementary") {
    ComplementaryParams p = config.complementary;
    p.integrator = config.integrator;
    return std::make_unique<ComplementaryFilter>(p);
  }
  if (config.filter == "layered") {
    LayeredParams p = config.layered;
    p.integrator = config.integrator;
    return std::make_unique<LayeredFilter>(p);
  }
  return nullptr;
}

InputGuardParams input_guard_params(const TrackerConfig& c) {
  InputGuardParams p;  // the guard checks the gap threshold's range
  p.gap_threshold_s = c.gap_threshold_s;
  p.gyro_range_rad_s = c.gyro_range_rad_s;
  p.accel_range_m_s2 = c.accel_range_m_s2;
  p.mag_range_uT = c.mag_range_uT;
  return p;
}

Tracker::Tracker(const TrackerConfig& config)
    : config_(config),
      filter_(make_filter(config)),
      guard_(input_guard_params(config)),
      rest_(config.rest),
      bias_(config.gyro_bias),
      calibration_(config.calibration),
      body_from_sensor_(config.axis_remap, config.mounting),
      remap_identity_(body_from_sensor_.is_identity()),
      calibration_identity_(config.calibration.is_identity() && !config.online_mag.enabled),
      startup_ns_(std::llround(config.startup_s * 1e9)) {
  if (!filter_) throw std::invalid_argument("unknown filter '" + config.filter + "'");
  if (config.online_mag.enabled) {
    online_mag_.emplace(config.online_mag.params, config.calibration.mag_hard_iron_uT, config.calibration.mag_soft_iron);
    if (config.online_mag.initial_state)
      if (const auto error = set_online_mag_state(*config.online_mag.initial_state))
        throw std::invalid_argument("online magnetometer calibration state: " + *error);
  }
}

std::optional<std::string> Tracker::set_online_mag_state(const OnlineMagState& state) {
  if (!online_mag_) return "online magnetometer calibration is off";
  if (auto error = online_mag_->set_state(state)) return error;
  if (state.ready) {
    calibration_.mag_hard_iron_uT = state.hard_iron_uT;
    calibration_.mag_soft_iron = state.soft_iron;
  } else {
    calibration_ = config_.calibration;
  }
  // Mid-run, the field the filter sees changes here.
  if (initialized_) filter_->field_calibration_changed();
  return std::nullopt;
}

void Tracker::learn_field(const ImuSample& raw, const GuardVerdict& v, const Vec3& omega_body_rad_s, bool mag_used,
                          bool field_disturbed) {
  // The gyro no longer links the readings across a gap or a clipped gyro.
  if (v.gap || v.gyro_saturated) online_mag_->restart();
  const Vec3 omega_sensor = remap_identity_ ? omega_body_rad_s : Vec3(body_from_sensor_.matrix().transpose() * omega_body_rad_s);
  const Vec3* mag_raw = mag_used && raw.mag_uT ? &*raw.mag_uT : nullptr;
  const bool was_ready = online_mag_->ready();
  if (!online_mag_->update(omega_sensor, v.dt_s, mag_raw, field_disturbed) || !online_mag_->ready()) return;
  calibration_.mag_hard_iron_uT = online_mag_->state().hard_iron_uT;
  calibration_.mag_soft_iron = online_mag_->state().soft_iron;
  // The field the filter sees changes at once: its reference (norm, dip) is the old field's.
  if (!was_ready) filter_->field_calibration_changed();
}

std::optional<Estimate> Tracker::update(const ImuSample& raw) {
  ++counters_.samples_in;
  // The sample is copied only when the calibration or the mounting changes it.
  ImuSample calibrated;
  if (!calibration_identity_) {
    calibrated = raw;
    calibration_.apply(calibrated);
  }
  const ImuSample& in = calibration_identity_ ? raw : calibrated;
  ImuSample remapped;
  if (!remap_identity_) {
    const BodyFromSensor& r = body_from_sensor_;
    remapped.timestamp_ns = in.timestamp_ns;
    remapped.host_receive_ns = in.host_receive_ns;
    remapped.gyro_rad_s = r.apply(in.gyro_rad_s);
    if (in.accel_m_s2) remapped.accel_m_s2 = r.apply(*in.accel_m_s2);
    if (in.mag_uT) remapped.mag_uT = r.apply(*in.mag_uT);
  }
  const ImuSample& s = remap_identity_ ? in : remapped;

  const GuardVerdict v = guard_.check(s, counters_);
  if (!v.accepted) return std::nullopt;
  ++counters_.samples_accepted;
  const Vec3* accel = v.accel_usable ? &*s.accel_m_s2 : nullptr;
  const Vec3* mag = v.mag_usable ? &*s.mag_uT : nullptr;

  std::uint32_t status = 0;
  if (!initialized_) {
    Quat q0 = Quat::Identity();
    if (config_.initial_q_world_body)
      q0 = normalized_or_identity(*config_.initial_q_world_body);
    else if (accel && mag)
      q0 = orientation_from_gravity_and_field(*accel, *mag);
    else if (accel)
      q0 = orientation_from_gravity(*accel);
    filter_->initialize(q0);
    initialized_ = true;
    first_timestamp_ns_ = s.timestamp_ns;
    awaiting_field_ = !config_.initial_q_world_body && !(accel && mag);
  } else if (awaiting_field_ && accel && mag) {
    // The first sample had no field (a magnetometer slower than the gyro): the heading was a guess.
    // The first reading within the start-up time sets it, as it would have on the first sample.
    awaiting_field_ = false;
    if (s.timestamp_ns - first_timestamp_ns_ < startup_ns_)
      filter_->initialize(orientation_from_gravity_and_field(*accel, *mag));
  }
  if (v.gap) {
    status |= kStatusGap;
    rest_.reset();
    filter_->restart_after_gap();
    last_mag_uT_.reset();  // the device may have turned in the gap
  }
  if (mag) last_mag_uT_ = *mag;
  if (v.any_saturated) status |= kStatusSaturated;
  if (v.gyro_held || v.accel_held || v.mag_held) status |= kStatusHeld;

  // Rest detection and bias run on the gyro as measured; a saturated gyro is never rest.
  const bool at_rest = rest_.update(s.gyro_rad_s, accel, v.dt_s) && !v.gyro_saturated;
  if (at_rest && !start_rest_done_ && rest_.quiet_since_start()) {
    // The start-up rest: the device has been still since its first sample, so whatever the
    // unknown bias integrated into q until now is spurious. Start over from the initial orientation
    // (given, or from the averaged gravity and the field), with the bias of this rest. The field is
    // the last reading, which the device, still since, still sees: a magnetometer slower than the
    // gyro has none on most samples, and gravity alone would throw the heading away.
    start_rest_done_ = true;
    Quat q0 = filter_->q_world_body();
    if (config_.initial_q_world_body)
      q0 = normalized_or_identity(*config_.initial_q_world_body);
    else if (rest_.has_accel() && last_mag_uT_)
      q0 = orientation_from_gravity_and_field(rest_.accel_lowpass_m_s2(), *last_mag_uT_);
    else if (rest_.has_accel())
      q0 = orientation_from_gravity(rest_.accel_lowpass_m_s2());
    filter_->initialize(q0);
  }
  if (!rest_.quiet_since_start()) start_rest_done_ = true;
  if (at_rest) {
    bias_.update_at_rest(s.gyro_rad_s, v.dt_s);
    ++counters_.rest_samples;
    status |= kStatusAtRest;
  }

  FilterStep step;
  step.dt_s = v.dt_s;
  step.long_step = v.long_step;
  step.reading_dt_s = v.reading_dt_s;
  step.omega_body_rad_s = s.gyro_rad_s - bias_.bias_rad_s();
  step.accel_m_s2 = accel;
  step.mag_uT = mag;
  step.at_rest = at_rest;
  step.gyro_held = v.gyro_held;
  step.accel_held = v.accel_held;
  step.gyro_clipped_axes = v.gyro_clipped_axes;
  filter_->update(step);

  const std::uint32_t filter_status = filter_->status();
  if (accel && (filter_status & kStatusAccelRejected)) ++counters_.accel_rejected;
  // Present but unusable; a held reading is no new reading, not a rejected one.
  if (!accel && s.accel_m_s2 && !v.accel_held) status |= kStatusAccelRejected;
  if (mag && (filter_status & kStatusMagDisturbed)) ++counters_.mag_disturbed;
  if (!mag && s.mag_uT && !v.mag_held) status |= kStatusMagDisturbed;
  status |= filter_status;
  if (!accel && (!s.accel_m_s2 || v.accel_held)) status &= ~static_cast<std::uint32_t>(kStatusAccelRejected);
  if (s.timestamp_ns - first_timestamp_ns_ < startup_ns_) status |= kStatusInitializing;

  Estimate e;
  e.timestamp_ns = s.timestamp_ns;
  // The filters keep q unit; normalize only what is not (never publish NaN).
  const Quat& q = filter_->q_world_body();
  const double q_norm2 = q.coeffs().squaredNorm();
  e.q_world_body = std::abs(q_norm2 - 1.0) < 1e-12 ? q : normalized_or_identity(q);
  e.gyro_bias_rad_s = bias_.bias_rad_s() + filter_->filter_bias_rad_s();
  e.omega_body_rad_s = s.gyro_rad_s - e.gyro_bias_rad_s;
  if (accel) {
    e.accel_m_s2 = *accel;
    e.accel_world_m_s2 = gravity_free_accel_world(e.q_world_body, *accel);
  }
  e.orientation_std = filter_->orientation_std();
  if (mag) e.mag_uT = *mag;
  if (const auto& d = raw.device_q_world_body_wxyz) {  // passed through beside imud's own: q_world_sensor · R_sensor_body
    const Quat q_world_sensor((*d)[0], (*d)[1], (*d)[2], (*d)[3]);  // w, x, y, z
    e.device_q_world_body = remap_identity_ ? q_world_sensor : Quat(q_world_sensor * Quat(Mat3(body_from_sensor_.matrix().transpose())));
  }
  e.status = status;
  // The gyro less the rest bias only: the filter's own bias learns from the field too, and a field
  // not yet calibrated would feed its errors back into the calibration.
  if (online_mag_)
    learn_field(raw, v, s.gyro_rad_s - bias_.bias_rad_s(), mag != nullptr, (filter_status & kStatusMagDisturbed) != 0);
  if (online_mag_) e.online_mag = MagCalibrationReport{online_mag_->state().hard_iron_uT, online_mag_->ready()};
  return e;
}

}  // namespace imud::fusion
