#pragma once
// One tracker per device: samples in, orientation estimates out.
//
// Stages, in order (docs/design.md: small pieces, each tested alone):
//   sensor calibration (sensor_calibration.hpp; with online_mag on, the magnetometer part is the
//   online estimate once it is ready, online_mag_calibration.hpp) → axis remap, then mounting rotation (mounting.hpp) → input rules (InputGuard: NaN, time order, gaps, saturation)
//   → rest detection and rest bias (RestDetector, GyroBiasEstimator) → bias removal
//   → filter (integration and correction, chosen by name).
// Initial orientation: TrackerConfig::initial_q_world_body when given, else from the first accepted
// sample's accelerometer (tilt) and magnetometer (heading, magnetic north = +y); identity when that
// sample has neither. When it has no field reading, the first sample with both within startup_s
// sets the orientation again. When the device rests from its first sample on, the orientation is set
// again when rest is declared (from the averaged gravity and the last field reading), since until
// then the still unknown bias was being integrated. kStatusInitializing is set for the first startup_s seconds (long enough for a
// start-up rest to yield a bias) and while the filter is in its own start-up phase.

#include "imud/fusion/axis_remap.hpp"
#include "imud/fusion/complementary_filter.hpp"
#include "imud/fusion/estimate.hpp"
#include "imud/fusion/filter.hpp"
#include "imud/fusion/gyro_bias.hpp"
#include "imud/fusion/imu_sample.hpp"
#include "imud/fusion/input_guard.hpp"
#include "imud/fusion/integrators.hpp"
#include "imud/fusion/layered_filter.hpp"
#include "imud/fusion/mounting.hpp"
#include "imud/fusion/online_mag_calibration.hpp"
#include "imud/fusion/rest_detector.hpp"
#include "imud/fusion/sensor_calibration.hpp"
#include "imud/fusion/tracker_counters.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace imud::fusion {

/// The tracker's online magnetometer calibration: whether it runs, its settings, and where it starts.
struct OnlineMagConfig {
  bool enabled = false;
  OnlineMagParams params;
  /// A saved estimate to start from (its own h, S, covariance and readiness); nullopt: from
  /// `calibration`'s magnetometer part with the initial uncertainties.
  std::optional<OnlineMagState> initial_state;
};

struct TrackerConfig {
  /// One of known_filter_names(): "layered" (default), "complementary" or "gyro".
  std::string filter = "layered";
  /// Parameters of the complementary filter (its integrator is taken from `integrator` below).
  ComplementaryParams complementary;
  /// Parameters of the layered filter (its integrator is taken from `integrator` below).
  LayeredParams layered;
  /// Strapdown method of every filter (see integrators.hpp). Default exponential: a MEMS gyro's
  /// reading is its mean rate over the interval that ends at it (the output of its decimation
  /// filter), for which one exponential step ω Δt is exact about a fixed axis; coning reads the
  /// samples as instantaneous rates at both ends of the step, half a step late for such a gyro.
  /// The complementary filter on BROAD (mean of the nine trials, 9D total / inclination): coning
  /// 2.51° / 0.84°, exponential 2.23° / 0.60° (better on eight trials); on the simulated wobble
  /// (interval means, 100 Hz) 1.37° / 0.84° against 0.67° / 0.29°. The layered filter uses it only
  /// with rates_are_interval_means off (it reads gyro samples as interval means itself; with
  /// instantaneous samples, choose coning).
  IntegratorKind integrator = IntegratorKind::exponential;
  /// Magnetometer and accelerometer calibration, in sensor axes, before the mounting; default none.
  SensorCalibration calibration;
  /// Body axes from sensor axes, a signed permutation (see axis_remap.hpp); default identity.
  AxisRemap axis_remap;
  /// Any rotation from the remapped sensor axes to the body's, after axis_remap (mounting.hpp):
  /// v_body = R(mounting) R_remap v_sensor; default identity.
  Quat mounting = Quat::Identity();
  /// Given initial orientation; nullopt: from the first accelerometer (and magnetometer) reading.
  std::optional<Quat> initial_q_world_body;
  /// A step longer than this is a gap and is not integrated [s]; range (0, kMaxGapThreshold_s].
  /// nullopt (default): learnt from the stream's own sample interval (input_guard.hpp).
  std::optional<double> gap_threshold_s;
  /// Sensor ranges for saturation (see input_guard.hpp); off by default.
  std::optional<double> gyro_range_rad_s;
  std::optional<double> accel_range_m_s2;
  std::optional<double> mag_range_uT;
  RestDetectorParams rest;
  GyroBiasParams gyro_bias;
  /// Online magnetometer calibration (online_mag_calibration.hpp); off by default: a calibrated
  /// device gains nothing from it, and it must not change what a calibrated device reports.
  OnlineMagConfig online_mag;
  /// kStatusInitializing lasts at least this long after the first sample [s]; default 1.5.
  double startup_s = 1.5;
};

/// The filters make_filter() knows, the default first.
std::vector<std::string> known_filter_names();
/// nullptr for an unknown name.
std::unique_ptr<OrientationFilter> make_filter(const TrackerConfig& config);
/// Sets a sensor latency of latency_s (0: off) for `filter`, the one rule for the configuration
/// file and the command line: the error to report ("must be >= 0", "must be at most …", "is a
/// setting of the layered filter, not of '…'"), or nullopt when it was set.
std::optional<std::string> set_latency(TrackerConfig& config, double latency_s);

/// Sets a fixed gap threshold of gap_threshold_s (range (0, kMaxGapThreshold_s]), the one rule
/// for the configuration file and the command line: the error to report, or nullopt when it was set.
std::optional<std::string> set_gap_threshold(TrackerConfig& config, double gap_threshold_s);

/// The input rules' part of the configuration: what the tracker and the offline smoother guard with.
InputGuardParams input_guard_params(const TrackerConfig& config);

class Tracker {
 public:
  /// Throws std::invalid_argument for an unknown filter name, a gap threshold out of range or a bad
  /// online_mag.initial_state.
  explicit Tracker(const TrackerConfig& config);

  /// nullopt when the sample is dropped (counters() says why); otherwise the estimate at its time.
  std::optional<Estimate> update(const ImuSample& sample);

  const TrackerCounters& counters() const { return counters_; }
  const TrackerConfig& config() const { return config_; }
  const OrientationFilter& filter() const { return *filter_; }
  /// The filter itself, for restoring its state (LayeredFilter::set_state and its siblings).
  OrientationFilter& filter() { return *filter_; }
  bool initialized() const { return initialized_; }
  /// The online magnetometer calibration, nullptr when it is off.
  const OnlineMagCalibrator* online_mag() const { return online_mag_ ? &*online_mag_ : nullptr; }
  /// Restores a saved online estimate (OnlineMagCalibrator::set_state); the error, or nullopt.
  /// "online magnetometer calibration is off" when it is.
  std::optional<std::string> set_online_mag_state(const OnlineMagState& state);

 private:
  /// Feeds the online magnetometer calibration with this sample (after the filter: its bias and
  /// disturbance flag) and applies a ready estimate from the next sample on.
  void learn_field(const ImuSample& raw, const GuardVerdict& v, const Vec3& omega_body_rad_s, bool mag_used,
                   bool field_disturbed);

  TrackerConfig config_;
  std::unique_ptr<OrientationFilter> filter_;
  InputGuard guard_;
  RestDetector rest_;
  GyroBiasEstimator bias_;
  TrackerCounters counters_;
  SensorCalibration calibration_;  // the stage applied: config's, with the online estimate's field part
  std::optional<OnlineMagCalibrator> online_mag_;
  bool initialized_ = false;
  BodyFromSensor body_from_sensor_;
  bool remap_identity_ = true;  // body_from_sensor_ is the identity
  bool calibration_identity_ = true;
  bool start_rest_done_ = false;  // the start-up rest (if any) has re-anchored the orientation
  std::optional<Vec3> last_mag_uT_;  // the last usable field reading (body), forgotten at a gap
  bool awaiting_field_ = false;  // initialized without a field reading: the first one sets heading
  std::int64_t first_timestamp_ns_ = 0;
  std::int64_t startup_ns_ = 0;
};

}  // namespace imud::fusion
