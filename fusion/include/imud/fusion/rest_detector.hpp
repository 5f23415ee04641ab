#pragma once
// Rest detection: the device is still when its gyro and accelerometer have been quiet for a while.
//
// Each signal is low-pass filtered (first order, time constant filter_tau_s); a sample is quiet when
// ‖gyro − lp(gyro)‖ ≤ gyro_threshold_rad_s, ‖accel − lp(accel)‖ ≤ accel_threshold_m_s2 (when the
// sample has an accelerometer), and ‖lp(gyro)‖ ≤ max_bias_rad_s (a steady rate larger than any
// plausible bias is motion, e.g. a turntable, not rest). Rest is declared once every sample for
// min_duration_s has been quiet, and ends at the first sample that is not. A gap restarts it.
// Thresholds follow VQF's rest detection (2°/s, 0.5 m/s², 1.5 s, τ 0.5 s).

#include "imud/fusion/rotation.hpp"

#include <optional>

namespace imud::fusion {

struct RestDetectorParams {
  /// Gyro deviation from its low-pass [rad/s]; default 2°/s; range > 0.
  double gyro_threshold_rad_s = 0.0349065850398866;
  /// Accelerometer deviation from its low-pass [m/s²]; default 0.5; range > 0.
  double accel_threshold_m_s2 = 0.5;
  /// Largest steady rate still taken as bias at rest [rad/s]; default 0.1 (5.7°/s); range > 0.
  double max_bias_rad_s = 0.1;
  /// Quiet time before rest is declared [s]; default 1.5; range ≥ 0.
  double min_duration_s = 1.5;
  /// Low-pass time constant [s]; default 0.5; range > 0.
  double filter_tau_s = 0.5;
};

class RestDetector {
 public:
  explicit RestDetector(const RestDetectorParams& params = {});
  /// Feeds one sample (gyro as measured, bias included); dt_s is the step before it (0 for the
  /// first); accel_m_s2 may be nullptr. Returns whether the device is at rest now.
  bool update(const Vec3& gyro_rad_s, const Vec3* accel_m_s2, double dt_s);
  void reset();
  bool at_rest() const { return at_rest_; }
  /// Low-passed gyro: the bias estimate's input while at rest.
  const Vec3& gyro_lowpass_rad_s() const { return gyro_lp_; }
  /// Low-passed accelerometer (valid once a sample had one): gravity while at rest.
  const Vec3& accel_lowpass_m_s2() const { return accel_lp_; }
  bool has_accel() const { return accel_initialized_; }
  /// True while every sample since the first (or the last reset) was quiet.
  bool quiet_since_start() const { return quiet_since_start_; }

 private:
  double alpha(double dt_s);

  RestDetectorParams params_;
  double gyro_threshold2_;
  double accel_threshold2_;
  double max_bias2_;
  bool initialized_ = false;
  bool accel_initialized_ = false;
  Vec3 gyro_lp_ = Vec3::Zero();
  Vec3 accel_lp_ = Vec3::Zero();
  double quiet_s_ = 0.0;
  bool at_rest_ = false;
  bool quiet_since_start_ = true;
  double cached_dt_s_ = -1.0;  // alpha is recomputed only when dt changes
  double cached_alpha_ = 0.0;
};

}  // namespace imud::fusion
