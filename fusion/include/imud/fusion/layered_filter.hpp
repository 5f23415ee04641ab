#pragma once
// "layered": the flagship filter. Orientation as three layers, each corrected by one sensor only:
//
//   q_world_body = q_heading ⊗ q_tilt ⊗ q_inertial_body
//
// - q_inertial_body: exact strapdown of the bias-corrected gyro (integrators.hpp) into an almost
//   inertial frame I. Nothing else touches it, so I drifts only as slowly as the gyro bias residual.
// - q_tilt (I → the 6D world): the accelerometer is rotated into I, where gravity is (nearly)
//   fixed, and low-passed there with a second-order Butterworth (butterworth_lowpass.hpp, τ =
//   accel_tau_s). Kinetic accelerations, which integrate to velocity changes and average out, are
//   removed; gravity passes. After each sample q_tilt is turned by the shortest rotation that makes
//   the low-passed, tilt-corrected reading vertical: the low-pass is the gain, so no further gain
//   is needed and the correction is never a raw per-sample accelerometer step.
// - q_heading (rotation about world z): the magnetometer, seen in the 6D world frame, gives the angle
//   of the field from magnetic north (+y, ENU); a first-order filter (τ = mag_tau_s) pulls the
//   heading angle toward it. Being a rotation about the vertical applied last, it cannot tilt roll or
//   pitch. Disturbances (norm, dip) switch it off (mag_disturbance.hpp), and the gyro rides them out.
//   A reading corrects with the gain of the time since the previous correction, so τ holds in
//   seconds whether the field comes with every gyro sample or with one in ten.
// - Gyro bias: a Kalman filter (bias_kalman.hpp) fed at rest by the low-passed gyro and in motion by
//   the layers' own corrections: a residual bias turns I at R b, and that is exactly the rate the
//   tilt layer (horizontal rows) and, in 9D with an undisturbed field, the heading layer (vertical
//   row) have to correct. The corrections are summed over bias_window_s and the Kalman filter steps
//   once per window.
// This is the structure of VQF (Laidig and Seel, Information Fusion 91, 2023), written from the
// paper; beyond it: the vertical bias from the heading layer, gyro samples read as interval means
// with a coning term, the first field reference learnt without rotation, and a per-sample path with
// no Kalman step, no asin and no atan2 in the steady state.
// Its orientation uncertainty (roll, pitch, heading std) is modelled from this state:
// orientation_uncertainty.hpp.

#include "imud/fusion/bias_kalman.hpp"
#include "imud/fusion/butterworth_lowpass.hpp"
#include "imud/fusion/clip_bridge.hpp"
#include "imud/fusion/filter.hpp"
#include "imud/fusion/integrators.hpp"
#include "imud/fusion/mag_disturbance.hpp"
#include "imud/fusion/orientation_uncertainty.hpp"

#include <cstdint>
#include <optional>

namespace imud::fusion {

/// The longest sensor latency the layered filter compensates (output_lead_s) [s]: a prediction
/// with the current rate is good for milliseconds, not for a tenth of a second.
inline constexpr double kMaxLatency_s = 0.05;
/// After a gyro clip the tilt and heading time constants are this fraction of theirs, for
/// accel_tau_s seconds: what the clip bridge (clip_bridge.hpp) did not get right is an error only
/// gravity and the field can see. How much that is depends on the clip. From the simulator's truth
/// (tests/fusion/imperfect_sim_test.cpp), 9D total / 6D inclination RMSE:
/// - short peaks through the rail (a swinging body, gyro clipped at 5 rad/s on 15 % of the rows),
///   where the bridge leaves about half a degree per clip: no catch-up 2.56° / 1.54°, 1/2 2.63° /
///   1.57°, 1/3 2.78° / 1.68°, 1/5 2.92° / 2.18°, 1/10 8.4° / 7.1° (kinetic acceleration passes);
/// - a spin whose rate sits at the rail (`sim tumbling`, ~3 rad/s, clipped at 2.95 and 2.9 rad/s),
///   where no peak can be bridged: 1/3 18.8° and 22.2°; with the heading alone catching up, 25.8°
///   and 40.1°.
/// One fraction for both: 1/3 costs the first case 0.2° and saves the second 7–18°.
/// The heading layer catches up with the tilt layer's catch-up time constant, not with 1/3 of its
/// own (heading_catch_up_tau_s): the catch-up lasts accel_tau_s (3 s), and at 1/3 of mag_tau_s
/// (5 s) the heading would have corrected only 45 % of what the clip added by then, at 1 s 95 %.
/// The field has no kinetic part to let in (the reason the tilt layer cannot go faster), only its
/// noise, which a second's readings average down. Same trials, heading at 5 s → 1 s: 2.78° →
/// 2.40° (9D; 6D is the tilt layer alone, unchanged at 1.68°), tumbling (clipped at 2.95 and
/// 2.9 rad/s) 18.8° → 19.1° and 22.2° → 22.5°. (All before the guess inside open clips,
/// ClipBridge::predicted_missed_rad, which takes the first case to 1.29° / 0.94°, the tumbling
/// unchanged at 19.1°.)
/// Also tried with the guess: no tilt catch-up at all (the swinging body's rows after a clip
/// 1.11° → 0.97°, the tumbling 19.1° → 27.4°); tilt catch-up only after a clip the bridge could not
/// measure (a later measured clip ending it early): 2.17° on the swinging body, worse than either.
inline constexpr double kCatchUpTauFraction = 1.0 / 3.0;
/// A magnetometer silent this long [s] counts as gone for the bias from the heading layer (its
/// last reading no longer stands for the time since); any slower field still corrects heading.
inline constexpr double kMagSilence_s = 1.0;

struct LayeredParams {
  /// Time constant of the accelerometer low-pass in the inertial frame [s]; default 3; range > 0.
  double accel_tau_s = 3.0;
  /// Time constant of the heading correction [s]; default 15 (BROAD mean total 2.06° at 12 s,
  /// 2.02° at 15, 2.00° at 20 with trial 25 at VQF's +10 % there, 2.02° at 25); range > 0.
  double mag_tau_s = 15.0;
  /// Low-pass of the gyro whose value is the bias measurement at rest [s]; default 0.5.
  double rest_gyro_tau_s = 0.5;
  /// The heading layer runs once per this period [s] with the gain of the period, on the mean of
  /// the field readings since its last run (in the 6D world frame): with τ = mag_tau_s of seconds,
  /// 50 corrections per second lose nothing (BROAD mean total 2.023° at 0.01 s and 0.02 s,
  /// inclination 0.600° at both) and keep most of the heading layer's cost off the per-sample
  /// path. Default 0.02; range ≥ 0 (0: every reading).
  double heading_period_s = 0.02;
  /// Bias from the tilt correction in motion; default on.
  bool motion_bias = true;
  /// In 9D, the heading correction also measures the world-vertical bias; default on.
  bool heading_bias = true;
  /// Length of a bias window [s]: the layers' corrections are summed over it and the Kalman filter
  /// steps once per window. The bias changes over minutes and its measurements pass the
  /// accelerometer low-pass (τ = accel_tau_s), so 20 updates per second lose nothing (BROAD, with
  /// heading_period_s 0.02: mean total 2.022°, inclination 0.600°, as at 0.025 s) and keep the 3×3
  /// Kalman step off the per-sample path. Default 0.05; range ≥ 0 (0: every sample).
  double bias_window_s = 0.05;
  /// Bias from the gyro at rest (beside the tracker's rest estimate); default on.
  bool rest_bias = true;
  /// Magnetic disturbance rejection; default on (off: every reading corrects the heading).
  bool mag_rejection = true;
  BiasKalmanParams bias;
  MagDisturbanceParams mag;
  /// Std of the bias the accelerometer keeps [m/s²], for the published tilt uncertainty only
  /// (orientation_uncertainty.hpp: a bias b tilts the estimate by b/g, which nothing in the filter
  /// can see). Default 0.05 (about 5 mg, 0.29° of tilt): a MEMS accelerometer after a six-position
  /// calibration (imuctl calibrate accel) whose bias still wanders with temperature and time; on
  /// the simulator's BMI088 model (a bias random walk of 3e-3 m/s³/√Hz) it is the RMS bias of a
  /// ten-minute run. Range [0, 100] (0: no such term).
  double accel_bias_sigma_m_s2 = 0.05;
  /// How a gyro sample is read. true (default): as the mean rate over the interval that ends at
  /// it, which is what a MEMS gyro with an internal decimation filter outputs; the step is then the
  /// angle increment ω_k Δt with the two-interval coning correction (Δt²/12) ω_{k−1} × ω_k (Savage,
  /// Strapdown Analytics, ch. 7), integrated exactly by the exponential map. On BROAD this halves
  /// the fast-rotation inclination error against reading samples as instantaneous rates (trial 07:
  /// 1.64° → 1.0°). false: samples are instantaneous rates, integrated by `integrator`.
  bool rates_are_interval_means = true;
  /// Where the accelerometer and magnetometer readings are rotated into the inertial frame. true
  /// (default; only with rates_are_interval_means): at the middle of the gyro interval that ended
  /// with them, q_inertial_body ⊗ exp(−ω Δt/2). It is the gyro's reading model applied to the other
  /// two sensors: a reading that is the mean over its interval of a vector fixed in the world is,
  /// to second order, that vector seen at the interval's middle. Rotated at the interval's end it is
  /// off by ω Δt/2, which the accelerometer low-pass keeps as a tilt error under a steady turn
  /// (a test works it out). BROAD: mean inclination 0.637° → 0.605°, trial 30 (stationary magnet,
  /// turning at 7 rad/s RMS) 1.23° → 0.99°; its heading gets worse (1.61° → 1.89°), as if that
  /// IMU's magnetometer lagged its gyro by more. false: at the end of the interval.
  bool midpoint_readings = true;
  /// Latency compensation [s]: the published orientation is predicted this far ahead with the
  /// current rate, q ⊗ exp(ω τ), for a gyro whose readings lag the motion (group delay of its
  /// internal filter, transport). The filter's own state is not predicted. Off by default: it is
  /// a property of the sensor and its clock, to be measured per device (a device's `latency_s`,
  /// `imuctl fuse --latency`); at most kMaxLatency_s. BROAD's IMU behaves as if its readings lagged
  /// the optical reference by about half a sample beyond the interval-mean reading (1.75 ms at
  /// 285.7 Hz lowers the mean inclination RMSE from 0.64° to 0.46°).
  std::optional<double> output_lead_s;
  /// Strapdown method of the inertial layer when rates_are_interval_means is false.
  IntegratorKind integrator = IntegratorKind::coning;
};

/// Time constant of the tilt low-pass while catching up after a clip [s]: kCatchUpTauFraction of
/// accel_tau_s (1 s by default).
inline double tilt_catch_up_tau_s(const LayeredParams& p) { return kCatchUpTauFraction * p.accel_tau_s; }
/// …and of the heading correction: the tilt layer's, or kCatchUpTauFraction of mag_tau_s if that is
/// shorter.
inline double heading_catch_up_tau_s(const LayeredParams& p) {
  const double own_s = kCatchUpTauFraction * p.mag_tau_s;
  return own_s < tilt_catch_up_tau_s(p) ? own_s : tilt_catch_up_tau_s(p);
}

/// What the layers corrected since the last bias update (one bias window).
struct LayeredBiasWindow {
  double duration_s = 0.0;
  Eigen::Vector2d tilt_rad = Eigen::Vector2d::Zero();  // world x, y rotation of the tilt layer
  double heading_rad = 0.0;                            // world z rotation of the heading layer
  bool motion = true;   // every step had an accelerometer reading and no rest
  bool heading = true;  // every step had a steady heading correction
  bool rest = true;     // every step was at rest
  int heading_corrections = 0;  // steady heading corrections summed in heading_rad
};

/// The tilt low-pass's start-up, as the motion bias sees it. The low-pass starts as the running
/// mean of the readings (ButterworthLowpass), so over its first t seconds the tilt layer corrects
/// the frame by the mean's changes as much as by the bias: readings spread by s about the vertical
/// (per horizontal axis) move the mean, and the frame, at about s / t. The bias filter's motion
/// measurement assumes the steady state, so its variance gets s² / t² more (BiasKalman,
/// update_in_motion): a body that swings from its first sample (a pendulum released, a wand in a
/// hand) has its kinetic acceleration in s, and its bias is no longer learnt from the mean's
/// settling (simulated swinging wobble, true bias 0.6 °/s: the estimate went to the 2 °/s clip in
/// half a second and was still 1.2 °/s off at 5 s; 6D inclination from 10 s 0.54° → 0.12°).
/// A body still or turning without kinetic acceleration has s at the accelerometer's noise, and
/// learns as before.
struct TiltStartUp {
  double elapsed_s = 0.0;       // accelerometer time the low-pass has run
  double angle_sum_rad2 = 0.0;  // Σ over those readings of their squared angle from the low-passed vertical, per axis
  std::uint64_t readings = 0;
  /// s² / t² [(rad/s)²]; 0 before the first reading.
  double bias_variance_rad2_s2() const {
    return readings > 0 && elapsed_s > 0.0 ? angle_sum_rad2 / static_cast<double>(readings) / (elapsed_s * elapsed_s) : 0.0;
  }
};

/// The filter's complete state: a LayeredFilter with the same params that is given another's
/// state (set_state) continues exactly as that one would, bit for bit. What is derived from the
/// params and the sample intervals (low-pass coefficients, gains) is not state: it is recomputed
/// when needed (LayeredFilter::Coefficients).
struct LayeredState {
  // The layers: q_world_body = q_heading ⊗ q_tilt ⊗ q_inertial_body.
  Quat q_inertial_body = Quat::Identity();
  Quat q_tilt = Quat::Identity();        // q_world6_inertial
  Quat q_heading = Quat::Identity();     // rotation about world z, q_world_world6
  Quat q_world_body = Quat::Identity();  // the last published orientation (with output_lead_s)
  std::uint32_t status = 0;              // of the last update

  // The inertial layer.
  Quat q_inertial_at_gyro = Quat::Identity();  // q_inertial_body at the last new gyro reading
  double gyro_elapsed_s = 0.0;                 // since the last new gyro reading
  Vec3 previous_omega_rad_s = Vec3::Zero();    // interval-mean readings: the last interval's rate
  bool has_previous_omega = false;
  HeldRateLine held_rate;                      // interval-mean readings: held rows' predicted rate
  LostRowsBridge lost_rows;                    // the last long step's bridge, until the next reading
  std::optional<Vec3> integrator_previous_rate_rad_s;  // instantaneous readings: the coning start
  ClipBridgeState clip;
  bool clipped = false;          // the gyro is at its rail (or its clip is still to close)
  bool catching_up = false;      // after a clip, for catch_up_left_s
  double catch_up_left_s = 0.0;

  // The tilt layer.
  ButterworthState<3> accel_lp;      // accelerometer in the inertial frame
  double inv_accel_lp_norm = 0.0;    // 1/‖accel_lp‖, refined each sample
  TiltStartUp tilt_start_up;         // since initialize(): what the low-pass's start-up costs the bias
  double accel_elapsed_s = 0.0;      // since the last accelerometer reading

  // The heading layer.
  double mag_elapsed_s = 0.0;        // since the last magnetometer reading
  double heading_elapsed_s = 0.0;    // since the last heading correction
  bool heading_started = false;
  bool last_heading_steady = false;
  Vec3 field6_sum_uT = Vec3::Zero(); // the field readings since the last heading correction, in the 6D world frame
  int field6_readings = 0;           // … how many
  double mag_init_gain = 1.0;        // 1/N over the first readings: fast initial heading
  MagDisturbanceState mag;

  // The gyro bias.
  BiasKalmanState bias;              // bias.bias_rad_s: residual bias removed by this filter, body
  Vec3 gyro_lp_rad_s = Vec3::Zero(); // low-passed raw gyro: the measurement at rest
  bool has_gyro_lp = false;
  // The motion measurement model passes R(q6) and R b̂ through the filters their measurements
  // went through (the accelerometer low-pass for x, y; the heading filter for z).
  ButterworthState<9> rotation_lp;
  ButterworthState<2> bias_world_lp;
  Vec3 vertical_row_lp = Vec3::Zero();
  double vertical_bias_lp_rad_s = 0.0;
  bool has_vertical_lp = false;
  LayeredBiasWindow window;

  // The orientation uncertainty (orientation_uncertainty.hpp).
  OrientationUncertaintyState uncertainty;
};

class LayeredFilter final : public OrientationFilter {
 public:
  explicit LayeredFilter(const LayeredParams& params = {});

  std::string_view name() const override { return "layered"; }
  void initialize(const Quat& q_world_body) override;
  void update(const FilterStep& step) override;
  const Quat& q_world_body() const override { return q_world_body_; }
  void restart_after_gap() override;
  /// The field reference is learnt again and the heading re-averaged from the next readings, as at
  /// start-up.
  void field_calibration_changed() override;
  Vec3 filter_bias_rad_s() const override { return bias_.bias_rad_s(); }
  std::uint32_t status() const override { return status_; }
  std::optional<OrientationStd> orientation_std() const override { return uncertainty_.std_deg(); }

  const LayeredParams& params() const { return params_; }
  /// Everything the filter remembers (a copy: the low-pass, Kalman and detector states are
  /// gathered from their owners).
  LayeredState state() const;
  /// Continues from `state`, which came from state() of a filter with the same params.
  void set_state(const LayeredState& state);
  const BiasKalman& bias_estimator() const { return bias_; }
  const MagDisturbanceDetector& mag_detector() const { return mag_detector_; }

 private:
  using BiasWindow = LayeredBiasWindow;

  /// What is derived from the params and a time between readings, each for the last interval it
  /// was asked for: recomputed only when that interval changes (every sample under jitter, once
  /// for a steady rate). Not state: a fresh filter recomputes the same values.
  struct Coefficients {
    double accel_dt_s = -1.0;          // accel for this time between accelerometer readings
    ButterworthCoefficients accel;
    double catch_up_dt_s = -1.0;       // catch_up: the accelerometer low-pass after a clip
    ButterworthCoefficients catch_up;
    double rest_gyro_dt_s = -1.0;      // rest_gyro_alpha for this time between gyro readings
    double rest_gyro_alpha = 1.0;
    double heading_dt_s = -1.0;        // mag_gain for this time between heading corrections
    double mag_gain = 0.0;
    double window_s = -1.0;            // window and window_heading_alpha for this bias window
    ButterworthCoefficients window;
    double window_heading_alpha = 0.0;
    double uncertainty_tilt_dt_s = -1.0;  // the uncertainty model's gains for this accelerometer interval
    double uncertainty_tilt_alpha = 0.0;
    double uncertainty_catch_up_alpha = 0.0;
    double uncertainty_tilt_residual_alpha = 0.0;
    double uncertainty_heading_dt_s = -1.0;  // and for this time between heading corrections
    double uncertainty_heading_residual_alpha = 0.0;
  };

  void update_coefficients(double dt_s);
  /// The inertial layer over one row of dt_s; a held gyro row predicts from the last reading along
  /// the rate's line (HeldRateLine), and the next new reading is integrated over the whole time
  /// since it. After lost rows (long_step) the step is bridged from the readings at its two ends
  /// (bridge_lost_rows); reading_dt_s is then the interval the reading after it stands for.
  void propagate(const Vec3& omega_body_rad_s, double dt_s, bool held, bool long_step, double reading_dt_s);
  /// After a gyro clip: what the bridge missed is an orientation error the gyro cannot see, so for
  /// accel_tau_s seconds the tilt low-pass runs with kCatchUpTauFraction of its time constant and
  /// the heading correction with heading_catch_up_tau_s().
  void start_catch_up();
  /// Tilt layer from one accelerometer reading; returns the world rotation (x, y) it applied, or
  /// nullopt when the reading gave none.
  std::optional<Eigen::Vector2d> correct_tilt(const Vec3& accel_m_s2, double dt_s);
  /// Heading layer; returns the rotation about world z it applied, nullopt when it made no steady
  /// correction (field disturbed or vertical, start-up averaging).
  /// One heading correction from the field in the 6D world frame (the mean of the readings since
  /// the last one) over dt_s.
  std::optional<double> correct_heading(const Vec3& field6_uT, double dt_s);
  /// Closes the bias window: one Kalman step from what the layers corrected over it.
  void update_bias(const Mat3& r_world6_body);

  LayeredParams params_;
  Coefficients coeffs_;

  // State (state() gathers it into a LayeredState; see there for what each is).
  Quat q_inertial_body_ = Quat::Identity();
  Quat q_tilt_ = Quat::Identity();
  Quat q_heading_ = Quat::Identity();
  Quat q_world_body_ = Quat::Identity();
  std::uint32_t status_ = 0;
  Quat q_inertial_at_gyro_ = Quat::Identity();
  double gyro_elapsed_s_ = 0.0;
  Vec3 previous_omega_rad_s_ = Vec3::Zero();
  bool has_previous_omega_ = false;
  HeldRateLine held_rate_;
  LostRowsBridge lost_rows_;
  Integrator integrator_;
  ClipBridge clip_bridge_;
  bool clipped_ = false;
  bool catching_up_ = false;
  double catch_up_left_s_ = 0.0;
  ButterworthLowpass<3> accel_lp_;
  double inv_accel_lp_norm_ = 0.0;
  TiltStartUp tilt_start_up_;
  double accel_elapsed_s_ = 0.0;
  double mag_elapsed_s_ = 0.0;
  double heading_elapsed_s_ = 0.0;
  Vec3 field6_sum_uT_ = Vec3::Zero();
  int field6_readings_ = 0;
  bool heading_started_ = false;
  bool last_heading_steady_ = false;
  double mag_init_gain_ = 1.0;
  MagDisturbanceDetector mag_detector_;
  BiasKalman bias_;
  Vec3 gyro_lp_rad_s_ = Vec3::Zero();
  bool has_gyro_lp_ = false;
  ButterworthLowpass<9> rotation_lp_;
  ButterworthLowpass<2> bias_world_lp_;
  Vec3 vertical_row_lp_ = Vec3::Zero();
  double vertical_bias_lp_rad_s_ = 0.0;
  bool has_vertical_lp_ = false;
  BiasWindow window_;
  OrientationUncertainty uncertainty_;
};

}  // namespace imud::fusion
