#pragma once
// "complementary": Mahony-style PI correction of the integrated gyro.
//
// Gravity: the measured specific force direction â (body) is compared with the predicted world up
// in the body frame, v̂ = R(q)ᵀ ẑ; the error e_g = â × v̂ turns the body toward agreement.
// Heading: the magnetometer is rotated into the world frame, only its horizontal part is kept, and
// its angle from magnetic north (+y, ENU) gives an error about world z alone, applied as e_m v̂ in the
// body, so the magnetometer can never tilt roll and pitch.
// Correction: ω = ω_gyro + k_P (e_g + e_m) + b_I with b_I' = k_I (e_g + e_m) (clamped), i.e. the
// integral term is a slowly adapting bias correction; the tracker reports it within gyro_bias.
// Kinetic acceleration: the accelerometer is low-passed in the world frame, where gravity is fixed
// (accel_lowpass_tau_s); optionally, no gravity correction is made while the reading's norm is off
// 1 g (the low-pass still takes the reading). A magnetometer whose norm or dip angle is off the
// reference is not used
// (the reference is the field seen during the start-up phase). A field that stays "disturbed" for
// mag_reacquire_s becomes the new reference (the disturbance is the environment now).
// Start-up: for startup_s after initialize() or a gap the proportional gains are multiplied by
// startup_gain_factor and the integral is frozen, so an imperfect initial orientation converges fast.
// Magnetometer rate: a reading corrects heading for the whole time since the previous reading (not
// for one gyro step), so the heading time constant is 1 / mag_gain_per_s in seconds whether the
// field comes with every sample or with one in ten (as x-IMU3 and many MEMS parts send it).
// Held gyro rows (a slower gyro written out at the row rate): the state stays at the last new
// reading, turned only by the corrections, and the published orientation is predicted from it
// with that reading's rate; the next new reading is integrated over the whole time since the last
// (integrating each row's repeat instead lags the motion by a row: on the simulator's wobble with
// the gyro new every second row and the accelerometer and magnetometer every fourth, 9D 3.88°
// against 2.63° this way, with the coning integrator; 0.98° with the exponential, clean 0.67°).
// Clipped gyro axes: the rotation the rail hid is bridged and guessed as in the layered filter
// (clip_bridge.hpp).

#include "imud/fusion/clip_bridge.hpp"
#include "imud/fusion/filter.hpp"
#include "imud/fusion/integrators.hpp"

#include <limits>
#include <optional>

namespace imud::fusion {

struct ComplementaryParams {
  /// Gravity proportional gain k_P [1/s]: the inverse time constant of tilt correction.
  /// Default 0.5 (τ = 2 s; tuned on BROAD, flat between 0.3 and 1); range ≥ 0.
  double accel_gain_per_s = 0.5;
  /// Heading proportional gain [1/s]; default 0.03 (τ ≈ 33 s: indoor fields are disturbed often,
  /// and the gyro holds heading well over that time; tuned on BROAD); range ≥ 0.
  double mag_gain_per_s = 0.03;
  /// Integral gain k_I [1/s²] (bias correction); off by default; range ≥ 0.
  std::optional<double> integral_gain_per_s2;
  /// Clamp of the integral term per axis [rad/s]; default 0.035 (2°/s).
  double integral_limit_rad_s = 0.035;
  /// Low-pass time constant of the accelerometer in the world frame [s]: each reading is rotated
  /// into the world with the current q and filtered there, so kinetic accelerations that average
  /// out over τ (shaking, back-and-forth translation) cancel, while gravity, fixed in the world,
  /// passes (VQF's idea). Default 3; nullopt: raw readings.
  std::optional<double> accel_lowpass_tau_s = 3.0;
  /// Gravity correction applied only while the current reading's norm is within this of 1 g:
  /// | ‖a‖ − g | ≤ this [m/s²] (5 accepts 4.8 to 14.8 m/s²; a norm test cannot tell +g from −g).
  /// The world-frame low-pass still takes every reading. Off by default: on BROAD it costs a little
  /// (mean total 2.63° at 5 m/s², 2.71° at 2 m/s², against 2.54° off).
  std::optional<double> accel_rejection_m_s2;
  /// Magnetometer used only when | ‖m‖ − reference | ≤ this [µT]; default 8; nullopt: no check.
  std::optional<double> mag_norm_tolerance_uT = 8.0;
  /// …and | dip − reference dip | ≤ this [rad]; default 0.15 (8.6°); nullopt: no check.
  std::optional<double> mag_dip_tolerance_rad = 0.15;
  /// A field rejected this long [s] becomes the new reference; default 20; nullopt: never.
  std::optional<double> mag_reacquire_s = 20.0;
  /// Start-up phase [s] after initialize() and after a gap; default 1.5; range ≥ 0.
  double startup_s = 1.5;
  /// Gain factor during start-up; default 10; range ≥ 1.
  double startup_gain_factor = 10.0;
  /// Strapdown method for the propagation.
  IntegratorKind integrator = IntegratorKind::coning;
};

/// The complete state, inspectable and restorable (tests, checkpoints).
struct ComplementaryState {
  Quat q_world_body = Quat::Identity();  // published: predicted to this row on a held gyro row
  Quat q_at_gyro = Quat::Identity();     // at the last new gyro reading, with the corrections since
  double gyro_elapsed_s = 0.0;           // since the last new gyro reading
  Vec3 last_gyro_rad_s = Vec3::Zero();   // that reading (bias-corrected), for a long step
  bool has_last_gyro = false;
  HeldRateLine held_rate;                // exponential integrator (interval means): held rows' predicted rate
  LostRowsBridge lost_rows;              // the last long step's bridge, until the next reading
  ClipBridgeState clip;                  // the clip bridge's
  Vec3 integral_rad_s = Vec3::Zero();    // b_I, added to the rate
  Vec3 accel_world_lp_m_s2 = Vec3::Zero();  // low-passed accelerometer in the world frame
  bool has_accel_lp = false;
  double time_since_start_s = 0.0;       // since initialize() or the last gap
  bool has_mag_reference = false;
  double mag_reference_norm_uT = 0.0;
  double mag_reference_dip_rad = 0.0;    // angle below the horizontal, positive down (north hemisphere)
  double mag_startup_weight = 0.0;       // samples averaged into the reference so far
  double mag_rejected_s = 0.0;           // how long the field has been rejected in a row
  double since_mag_s = 0.0;              // time since the last magnetometer reading (or start, gap)
  double since_accel_s = 0.0;            // time since the last accelerometer reading (or start, gap)
  // The readings' norm and sine of dip low-passed over kMagTestLowpass_s: what the tolerances test.
  double mag_norm_lp_uT = 0.0;
  double mag_sin_dip_lp = 0.0;
  bool has_mag_lp = false;
};

/// The field's norm and dip are tested low-passed over this [s], so that the test sees the same
/// noise at any field rate: a reading's own noise grows as the square root of the rate (the
/// simulated wobble's magnetometer at 1 kHz: 6 µT per axis), and tested reading by reading, 38 % of
/// the readings at 1 kHz were rejected, 4 in 12,000 at 100 Hz (heading RMSE 3.04° against 0.92°).
/// The layered filter's detector low-passes over the same 0.05 s (mag_disturbance.hpp).
inline constexpr double kMagTestLowpass_s = 0.05;

class ComplementaryFilter final : public OrientationFilter {
 public:
  explicit ComplementaryFilter(const ComplementaryParams& params = {});

  std::string_view name() const override { return "complementary"; }
  void initialize(const Quat& q_world_body) override;
  void update(const FilterStep& step) override;
  const Quat& q_world_body() const override { return state_.q_world_body; }
  void restart_after_gap() override;
  Vec3 filter_bias_rad_s() const override { return -state_.integral_rad_s; }
  std::uint32_t status() const override { return status_; }

  const ComplementaryParams& params() const { return params_; }
  /// Everything the filter remembers (a copy: the clip bridge's state is gathered from it).
  ComplementaryState state() const {
    ComplementaryState s = state_;
    s.clip = clip_.state();
    return s;
  }
  void set_state(const ComplementaryState& state) {
    state_ = state;
    clip_.set_state(state.clip);
    state_.clip = {};
  }

 private:
  /// Heading error about world z [rad-ish: sin of the angle], 0 when the field is not used.
  /// `interval_s`: the time the reading stands for (since the previous one).
  double heading_error(const Vec3& mag_body_uT, const Vec3& up_body, const Vec3& mag_world_uT,
                       bool in_startup, double interval_s);

  ComplementaryParams params_;
  // Derived once from params_.
  double accel_norm_low2_ = 0.0;
  double accel_norm_high2_ = 0.0;
  double integral_gain_per_s2_ = 0.0;
  double cached_dt_s_ = -1.0;  // the low-pass coefficient is recomputed only when the interval changes
  double cached_alpha_ = 1.0;
  double cached_mag_interval_s_ = -1.0;  // the same for the field test's low-pass
  double cached_mag_alpha_ = 1.0;
  // sin of the dip tolerance bounds, for the reference dip they were computed from (NaN: none).
  double dip_bounds_for_reference_rad_ = std::numeric_limits<double>::quiet_NaN();
  double sin_dip_low_ = -1.0;
  double sin_dip_high_ = 1.0;

  ComplementaryState state_;  // its `clip` stays empty: the bridge below holds that part
  ClipBridge clip_;
  Integrator integrator_;
  std::uint32_t status_ = 0;
};

}  // namespace imud::fusion
