#pragma once
// A slow, obvious implementation of the layered filter (fusion/include/imud/fusion/layered_filter.hpp),
// for tests only: the same algorithm (three layers, the accelerometer low-pass in the inertial
// frame, the heading filter, the bias windows), written the plain way. Every rotation is Eigen's
// general quaternion product followed by a normalization; exponentials are Eigen::AngleAxisd, the
// tilt correction is Quaterniond::FromTwoVectors, the azimuth is atan2, the midpoint rotation is the
// exact exp(−ω Δt/2), and every coefficient is recomputed from its formula where it is used. The
// parts with tests of their own are reused: the Butterworth structure (coefficients recomputed each
// call), BiasKalman, MagDisturbanceDetector and ClipBridge. What differs from the fast filter is
// marked "Obvious form:" in the .cpp, with the shortcut it replaces.
//
// The fast filter must follow this one sample by sample (tests/fusion_data/layered_reference_test.cpp):
// the difference is what its shortcuts cost, and a broken shortcut shows up there.
#include "imud/fusion/bias_kalman.hpp"
#include "imud/fusion/butterworth_lowpass.hpp"
#include "imud/fusion/clip_bridge.hpp"
#include "imud/fusion/filter.hpp"
#include "imud/fusion/layered_filter.hpp"
#include "imud/fusion/mag_disturbance.hpp"

#include <optional>

namespace imud::fusion::reference {

/// Two of the fast filter's shortcuts are approximations by design rather than exact rewritings:
/// the midpoint rotation to second order and atan's series near north. The reference can take them
/// too (each written its own way), so that a comparison tells their error apart from the rest.
struct ReferenceApproximations {
  bool second_order_midpoint = false;
  bool atan_series_near_north = false;
};

class ReferenceLayeredFilter final : public OrientationFilter {
 public:
  /// Covers the default reading model only (rates_are_interval_means); throws std::invalid_argument
  /// otherwise (the instantaneous-rate integrators have their own tests).
  explicit ReferenceLayeredFilter(const LayeredParams& params = {}, const ReferenceApproximations& approximations = {});

  std::string_view name() const override { return "layered-reference"; }
  void initialize(const Quat& q_world_body) override;
  void update(const FilterStep& step) override;
  const Quat& q_world_body() const override { return q_world_body_; }
  void restart_after_gap() override;
  Vec3 filter_bias_rad_s() const override { return bias_.bias_rad_s(); }
  std::uint32_t status() const override { return status_; }

 private:
  void propagate(const Vec3& omega_rad_s, double dt_s, bool held, bool long_step, double reading_dt_s);
  std::optional<Eigen::Vector2d> correct_tilt(const Vec3& accel_m_s2, double dt_s);
  std::optional<double> correct_heading(const Vec3& field6_uT, double dt_s);
  void update_bias(const Mat3& r_world6_body);

  LayeredParams params_;
  ReferenceApproximations approximations_;

  Quat q_inertial_body_ = Quat::Identity();
  Quat q_tilt_ = Quat::Identity();     // q_world6_inertial
  Quat q_heading_ = Quat::Identity();  // q_world_world6, about z
  Quat q_world_body_ = Quat::Identity();
  std::uint32_t status_ = 0;

  Quat q_inertial_at_gyro_ = Quat::Identity();
  double gyro_elapsed_s_ = 0.0;
  Vec3 previous_omega_rad_s_ = Vec3::Zero();
  bool has_previous_omega_ = false;
  // Held rows: the reading before the last (when adjacent to it), and the two readings' intervals.
  std::optional<Vec3> rate_before_rad_s_;
  LostRowsBridge lost_rows_;  // open until the reading after a long step's next
  double last_reading_dt_s_ = 0.0;
  double before_reading_dt_s_ = 0.0;
  ClipBridge clip_bridge_;
  bool clipped_ = false;
  bool catching_up_ = false;
  double catch_up_left_s_ = 0.0;

  ButterworthLowpass<3> accel_lp_;
  double accel_elapsed_s_ = 0.0;
  double last_accel_dt_s_ = 0.0;  // the last positive accelerometer interval (see correct_tilt)
  // The low-pass's start-up (TiltStartUp in layered_filter.hpp): time run, the readings' squared
  // angles from the low-passed vertical per axis, summed, and how many.
  double tilt_elapsed_s_ = 0.0;
  double tilt_angle2_sum_rad2_ = 0.0;
  int tilt_readings_ = 0;

  double mag_elapsed_s_ = 0.0;
  double heading_elapsed_s_ = 0.0;
  Vec3 field6_sum_uT_ = Vec3::Zero();
  int field6_readings_ = 0;
  double last_heading_dt_s_ = 0.0;  // the last positive heading interval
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
  LayeredBiasWindow window_;
};

}  // namespace imud::fusion::reference
