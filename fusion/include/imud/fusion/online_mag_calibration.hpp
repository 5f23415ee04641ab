#pragma once
// Online magnetometer calibration: hard iron h [µT] and soft iron S (m_cal = S (m_raw − h), the model
// of sensor_calibration.hpp and `imuctl calibrate mag`) learnt while the device turns, from the gyro.
//
// Principle. A field fixed in the world, seen from a turning body, turns by the inverse of the
// body's rotation: with C_ab the rotation from body frame b (now) to body frame a (earlier), the
// calibrated readings obey S (m_a − h) = C_ab S (m_b − h). The hard iron turns with the body and
// so does not obey it: it shows as the part of the reading that does not rotate. The gyro gives
// C_ab between two readings, so every pair of readings taken a turn apart is a measurement of
// (h, S) that needs neither the field's norm nor its direction in the world nor the orientation:
//   r(h, S) = C_ab S (m_b − h) − S (m_a − h) = 0 + noise.
// This is the "gyro-aided" or "attitude-independent with angular rate" formulation of Troni and
// Whitcomb ("Adaptive estimation of measurement bias in three-dimensional field sensors with
// angular rate sensors: theory and comparative experimental evaluation", Robotics: Science and
// Systems 2013; their ṁ = −ω × (m − b) is the differential form of r) and of Kok and Schön
// ("Magnetometer calibration using inertial sensors", IEEE Sensors Journal 16(14), 2016, who solve
// the full problem by maximum likelihood in batch), written here as a recursive estimator.
//
// Why this estimator and not a recursive sphere/ellipsoid fit: the sphere fit needs the field's
// norm to be the same everywhere the device goes, and every reading far off the sphere (a magnet,
// steel nearby) pulls it; here only a field that changes *between the two readings of a pair* (a
// few seconds apart) does, and a pair is checked against its prediction before it is used. It also
// needs no coverage bookkeeping: the covariance says which directions of (h, S) the turns so far have
// shown. The gyro's own errors enter through C_ab, but over a pair's span they are small (0.1 °/s of
// bias over 2 s is 0.2°: 0.17 µT on a 50 µT field) and are part of the measurement noise below.
//
// Estimator: r is bilinear in (h, S), but with k = S h it is linear,
//   r = C_ab S m_b − S m_a − (C_ab − I) k,
// so a plain (linear) Kalman filter on x = (k [µT], δs [5]) is exact: no linearisation, hence none
// of the inconsistency of an extended Kalman filter started tens of µT from the truth (which, tried
// first, shrank S's covariance around a wrong S within seconds). δs are the five entries of a
// symmetric trace-free δS added to the starting S: r is homogeneous in (S, k), so their common scale
// is not observable and S keeps the starting value's trace (S → 0 would otherwise fit every pair).
// h = S⁻¹ k is reported. The covariance P is explicit; it starts at
// initial_hard_iron_sigma_uT / initial_soft_iron_sigma (or the saved state's own) and grows by a
// slow random walk so the estimate can follow a drifting sensor. Measurements:
//   - Readings are averaged over window_s (a few readings; an interval mean over the window,
//     which belongs to the body's orientation at the window's middle) into an entry, with the
//     gyro-integrated orientation of that middle.
//   - Each new entry is paired with the kept entry (at most max_pair_age_s old) the body has turned
//     the most from, when that is at least pair_angle_rad; that entry is then used up, so every
//     entry is used at most once as the earlier and once as the later reading of a pair (no
//     measurement counted twice). Information grows as the square of the angle and the gyro's error
//     with the age; the most turned entry also finds the turn in a motion that goes back and forth.
//   - Noise: σ² = noise_uT² (1/n_a + 1/n_b) per axis for the readings' means, plus (gyro_sigma_rad_s
//     · age · ‖f‖)² for the gyro's error over the pair's span, plus (timing_sigma_s · ‖ω‖ · ‖f‖)²
//     for each reading's timing against the gyro (a lag that is nothing at rest is degrees in a
//     fast turn).
//   - Gates, so that a disturbed field does not corrupt the estimate: a pair whose innovation is
//     beyond gate_chi2 (χ² with 3 degrees of freedom; 16.3 is the 99.9 % point) is rejected; once the
//     estimate is ready, an entry whose calibrated norm is off the learnt norm by more than
//     norm_tolerance (or that the heading filter's disturbance detector flagged) is not used.
//   - Pairs gated, entries found disturbed, or (once ready) pairs whose mean normalized innovation
//     squared no longer fits the noise model, again and again for relearn_s, mean the estimate is
//     no longer the sensor's (a magnet fixed to the body has been taken off): the covariance starts
//     over.
// Ready: the hard iron's largest standard deviation is below ready_hard_iron_sigma_uT (and, with
// soft iron, S's below ready_soft_iron_sigma) after at least min_updates pairs, with residuals that
// fit the noise model (mean normalized innovation squared at most ready_max_nis: Bar-Shalom, Li and
// Kirubarajan, "Estimation with Applications to Tracking and Navigation", 2001, §5.4). Only then does the
// tracker apply it; until then it applies the starting (configured or saved) calibration. Ready is
// kept until a relearn (the tracker then keeps the last ready value until the new one is ready).
// Measured (tests/fusion/online_mag_sim_test.cpp, tests/calib/online_mag_broad_test.cpp, README.md
// "Online magnetometer calibration"): on the simulator ready after 3.5 s with h within 0.26 µT; on
// BROAD with a known distortion within 0.4–2.2 µT where the device turns through tens of degrees,
// 3–8 µT and ready only after 37–42 s where it turns little (tapping, vibration, a slow
// translation): the readings then span too little of the sphere to tell h from S well, the limit of
// any gyro-aided or sphere fit.
//
// Frames: sensor axes (before the mounting), like [device.calibration]; the gyro rate given to
// update() is in sensor axes with the bias removed (the tracker removes its rest bias only: the
// filter's own bias also learns from the field, and an uncalibrated field would feed back into it).

#include "imud/fusion/rotation.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace imud::fusion {

struct OnlineMagParams {
  /// Learn the soft iron S too (else only h; S stays the starting value); default true.
  bool soft_iron = true;
  /// Noise of one field reading, per axis [µT]; default 1 (MEMS magnetometers at 100–300 Hz:
  /// BMM150's 0.6 µT RMS at 10 Hz is 2.7 µT at 200 Hz, LIS3MDL 0.3 µT). Range > 0.
  double noise_uT = 1.0;
  /// Error of the bias-corrected gyro rate over a pair's span [rad/s]; default 0.1 °/s. Range ≥ 0.
  double gyro_sigma_rad_s = 0.1 * 0.017453292519943295;
  /// Readings averaged into one entry [s]; default 0.02 (the body turns little in it). Range > 0.
  double window_s = 0.02;
  /// Oldest reading a pair may use [s]; default 10: there the gyro's error (gyro_sigma_rad_s over
  /// the span, 0.87 µT on 50 µT) is as large as one reading's noise. Range > 0.
  double max_pair_age_s = 10.0;
  /// Uncertainty of the magnetometer's timing against the gyro's [s]: a reading taken τ off the
  /// time the gyro says is the field turned by ω τ; default 0.005 (half the period of a 100 Hz
  /// magnetometer that is not synchronised with the gyro). Range ≥ 0.
  double timing_sigma_s = 0.005;
  /// Rotation between a pair's readings before it is used [rad]; default 0.1 (5.7°). A pair takes
  /// the kept reading the body has turned the most from, so this is only the floor: above it a
  /// larger turn is used when there is one. It must be below the turns of the smallest motion to
  /// learn from. The simulator's wobble (tests/fusion/online_mag_sim_test.cpp, 180 s), h error at a
  /// floor of 0.1 / 0.25 / 0.5 / 1.0 rad: swings of ±6° 7.3 µT (ready after 99 s) / never ready at
  /// the others; ±20° 2.5 / 2.5 / 2.3 / 2.2 µT; ±60° 0.26 / 0.24 / 0.22 / 0.20 µT. Range > 0.
  double pair_angle_rad = 0.1;
  /// Starting uncertainty of h [µT] and of each entry of S [1], when no saved state says
  /// otherwise; defaults 100 and 0.3.
  double initial_hard_iron_sigma_uT = 100.0;
  double initial_soft_iron_sigma = 0.3;
  /// Random walk of h [µT/√s] and of S [1/√s]: how fast the estimate may follow a change; defaults
  /// 0.01 (0.6 µT in an hour) and 1e-5.
  double hard_iron_walk_uT_per_sqrt_s = 0.01;
  double soft_iron_walk_per_sqrt_s = 1e-5;
  /// Ready when h's largest standard deviation is below this [µT]; default 1. The heading sees the
  /// field's horizontal part, so a 1 µT error turns it by up to atan(1 µT / B_horizontal): 1.1° where
  /// that is 50 µT, 3.6° at BROAD's 15.8 µT (dip 69°). Stricter is not better: on distorted BROAD at
  /// 0.5 or 0.3 µT, trials 11, 25 and 27 (tapping, vibration, a slow translation: little rotation)
  /// were never ready, and the others moved by −0.6° to +0.15° (9D total after the first minute).
  double ready_hard_iron_sigma_uT = 1.0;
  /// …and S's largest below this (with soft_iron); default 0.02.
  double ready_soft_iron_sigma = 0.02;
  /// …after at least this many pairs; default 100.
  int min_updates = 100;
  /// …while the mean normalized innovation squared (per degree of freedom, over ~100 pairs) is at
  /// most this: the residuals are as large as the noise model says, so the covariance can be
  /// believed; default 3.
  double ready_max_nis = 3.0;

  /// Innovation gate, χ² with 3 degrees of freedom; default 16.27 (99.9 %).
  double gate_chi2 = 16.27;
  /// Calibrated norm off the learnt norm by more than this (relative) is a disturbed field, once
  /// ready; default 0.1 (the layered filter's own norm tolerance).
  double norm_tolerance = 0.1;
  /// Time constant of the learnt norm [s]; default 20.
  double norm_tau_s = 20.0;
  /// Every pair gated for this long [s]: the estimate is no longer the sensor's (a magnet fixed to
  /// the body, or removed from it) and is learnt again; default 20, the layered filter's
  /// new_field_s (a changed field that lasts that long is the new field).
  double relearn_s = 20.0;
};

/// The estimate, as a plain value to save and restore (another device's state is another value).
struct OnlineMagState {
  Vec3 hard_iron_uT = Vec3::Zero();
  Mat3 soft_iron = Mat3::Identity();
  /// Covariance of (k = S h [µT], the five soft-iron entries δS00, δS11, δS01, δS02, δS12 [1] of
  /// the trace-free change of S; δS22 = −δS00 − δS11).
  Eigen::Matrix<double, 8, 8> covariance = Eigen::Matrix<double, 8, 8>::Zero();
  bool ready = false;
  std::uint64_t updates = 0;  // pairs used
};

struct OnlineMagCounters {
  std::uint64_t pairs_used = 0;
  std::uint64_t pairs_gated = 0;      // innovation beyond gate_chi2
  std::uint64_t entries_disturbed = 0;  // norm off, or the filter flagged the field
  std::uint64_t relearns = 0;           // started over after relearn_s of gated pairs
  /// Mean normalized innovation squared per degree of freedom over the last ~100 pairs (used or
  /// gated): 1 when the noise model fits.
  double nis_mean = 0.0;
};

class OnlineMagCalibrator {
 public:
  /// Starts from h0, S0 (the configured calibration, identity for none) with the initial
  /// uncertainties; the trace of S0 is the scale S keeps.
  OnlineMagCalibrator(const OnlineMagParams& params, const Vec3& h0_uT, const Mat3& s0);

  /// Forgets the kept readings and the orientation that links them (a gap, a clipped gyro: the
  /// rotation since is not known). The estimate stays.
  void restart();
  /// One gyro step of dt_s [s] ending at this sample (sensor axes, bias removed, rad/s), then this
  /// sample's new field reading (raw, sensor axes, µT; nullptr: none). field_disturbed: the heading
  /// filter saw the (calibrated) field as disturbed. Returns true when the estimate changed.
  bool update(const Vec3& omega_sensor_rad_s, double dt_s, const Vec3* mag_raw_uT, bool field_disturbed);

  const OnlineMagState& state() const { return state_; }
  /// Restores a saved state; the error (nonfinite, S not symmetric positive definite, covariance
  /// not symmetric with a positive diagonal) or nullopt when taken.
  std::optional<std::string> set_state(const OnlineMagState& s);
  bool ready() const { return state_.ready; }
  const OnlineMagCounters& counters() const { return counters_; }
  const OnlineMagParams& params() const { return params_; }
  /// Largest standard deviation of h [µT], from the covariance.
  double hard_iron_sigma_uT() const;

 private:
  struct Entry {
    Vec3 mean_uT = Vec3::Zero();
    Quat q_ref_body = Quat::Identity();  // at the middle of the entry's window
    double time_s = 0.0;                 // of that middle, on the estimator's own clock
    double rate2_rad2_s2 = 0.0;          // squared mean rate over the window
    int readings = 0;
    bool disturbed = false;
    bool used = false;  // already the earlier reading of a pair
  };
  static constexpr std::size_t kCapacity = 256;

  void close_window();
  bool pair(const Entry& a, const Entry& b);
  void check_ready();
  /// Back to the initial uncertainty, not ready (relearn_s of rejection).
  void relearn();
  /// Counts the time since the last used pair over which the data was rejected.
  void count_rejection(double time_s);

  OnlineMagParams params_;
  OnlineMagState state_;
  OnlineMagCounters counters_;
  Quat q_ref_body_ = Quat::Identity();  // integrated gyro, from the last restart
  double time_s_ = 0.0;                 // since construction
  double last_predict_s_ = 0.0;
  int steps_since_normalize_ = 0;
  // The window being filled.
  Quat q_window_start_ = Quat::Identity();
  Quat q_last_reading_ = Quat::Identity();  // where the next reading's interval starts
  double window_start_s_ = 0.0;
  double last_reading_s_ = 0.0;
  Vec3 window_sum_uT_ = Vec3::Zero();
  int window_readings_ = 0;
  bool window_disturbed_ = false;
  // Kept entries, oldest first (a ring).
  std::array<Entry, kCapacity> ring_{};
  std::size_t ring_head_ = 0;
  std::size_t ring_size_ = 0;
  double norm_ref_uT_ = 0.0;  // learnt calibrated norm, 0: none yet
  double rejected_s_ = 0.0;      // time over which every pair was gated or every entry disturbed
  double last_rejection_s_ = -1.0;  // time of the last rejection counted, -1: none since a used pair
};

}  // namespace imud::fusion
