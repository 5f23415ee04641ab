#pragma once
// Gyro bias as a three-state Kalman filter with an explicit covariance, fed at rest and in motion.
//
// State: the bias b (body frame, rad/s) the filter still has to remove, covariance P (rad/s)².
// Process: a random walk, P grows by V = σ_forget² Δt / T_forget per step (up to the initial
// variance), so an estimate that is never confirmed is slowly forgotten.
// Measurements, y = H b + noise with noise covariance W:
//   at rest    H = I, y = the low-passed gyro (what is left of the bias after the rest estimate);
//   in motion  H = LP(R), y = the rate at which the tilt correction turns the frame, plus LP(R b̂):
//              a bias b integrated into the gyro frame drifts it at R b (R: body to world), and the
//              accelerometer correction, which works on the low-passed accelerometer, cancels a
//              low-passed version of that drift; R and R b̂ pass through the same low-pass so that
//              model and measurement see the same dynamics. Only the two horizontal rows carry
//              information (gravity says nothing about rotation about the vertical); the vertical row
//              is a weak pull of the world-vertical bias toward zero, unless the heading layer
//              measures it: in 9D, with an undisturbed field, its correction rate is the vertical
//              drift in the same way (through its own first-order filter).
// The measurement variance for a target steady-state uncertainty σ with one update per step is
// W = σ⁴ / V + σ² (the fixed point of P⁻ = P + V, P⁺ = P⁻ W / (P⁻ + W) at P⁺ = σ²), so the
// parameters are uncertainties, not raw noise figures. Disagreements and the estimate are clipped.

#include "imud/fusion/rotation.hpp"

namespace imud::fusion {

struct BiasKalmanParams {
  /// Initial uncertainty [rad/s]; default 0.5 °/s; range > 0.
  double initial_sigma_rad_s = 0.5 * 0.017453292519943295;
  /// Process noise: the variance grows by (forget_sigma)² per forget_time [rad/s, s]; defaults
  /// 0.1 °/s and 100 s.
  double forget_sigma_rad_s = 0.1 * 0.017453292519943295;
  double forget_time_s = 100.0;
  /// Steady-state uncertainty reached under motion updates [rad/s]; default 0.04 °/s. BROAD mean
  /// 9D total / inclination with the layered filter: 2.040° / 0.597° at 0.03 °/s, 2.023° / 0.600° at
  /// 0.04, 2.024° / 0.605° at 0.05, 2.035° / 0.613° at 0.07 (2.13° total at 0.1; measured with 25 ms
  /// bias windows and 10 ms heading steps): the total is flat from 0.04 to 0.05, and below that the
  /// bias follows the tilt's errors more closely than the heading likes.
  double motion_sigma_rad_s = 0.04 * 0.017453292519943295;
  /// The world-vertical row weighs this times less than the horizontal ones; default 1e-4.
  double vertical_weight = 1e-4;
  /// The vertical row measured by the heading correction (9D) weighs this times less than the
  /// horizontal rows; default 0.3 (the field is noisier and more often distorted than gravity).
  double heading_weight = 0.3;
  /// Steady-state uncertainty under rest updates [rad/s]; default 0.01 °/s.
  double rest_sigma_rad_s = 0.01 * 0.017453292519943295;
  /// Clip of disagreements and of the estimate, per axis [rad/s]; default 2 °/s.
  double clip_rad_s = 2.0 * 0.017453292519943295;
};

struct BiasKalmanState {
  Vec3 bias_rad_s = Vec3::Zero();
  Mat3 covariance = Mat3::Zero();  // (rad/s)²; set to the initial variance by reset()
};

class BiasKalman {
 public:
  explicit BiasKalman(const BiasKalmanParams& params = {});

  void reset();
  /// Process step for dt_s (recomputes the noise figures when dt changes).
  void predict(double dt_s);
  /// Rest update with the low-passed gyro [rad/s, body].
  void update_at_rest(const Vec3& gyro_lowpass_rad_s);
  /// Motion update: y (world, rad/s) and H = LP(R_world_body). y's x, y come from the tilt
  /// correction; its z from the heading correction when vertical_measured, else the vertical row
  /// is the weak prior (world-vertical bias zero) and y's z is ignored. start_up_variance
  /// [(rad/s)²] is added to the horizontal rows' (the tilt low-pass's start-up, TiltStartUp in
  /// layered_filter.hpp).
  void update_in_motion(const Vec3& y_world_rad_s, const Mat3& h_world_body, bool vertical_measured,
                        double start_up_variance = 0.0);

  const Vec3& bias_rad_s() const { return state_.bias_rad_s; }
  const BiasKalmanState& state() const { return state_; }
  void set_state(const BiasKalmanState& s) { state_ = s; }

 private:
  void correct(const Vec3& error, const Mat3& h, const Vec3& w_diag);

  BiasKalmanParams params_;
  double p0_ = 0.0;
  double cached_dt_s_ = -1.0;
  double v_ = 0.0;
  double w_motion_ = 0.0;
  double w_vertical_ = 0.0;
  double w_heading_ = 0.0;
  double w_rest_ = 0.0;
  BiasKalmanState state_;
};

}  // namespace imud::fusion
