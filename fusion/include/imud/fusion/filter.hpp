#pragma once
// The interface every orientation filter implements, so the tracker (and the flagship filter that
// follows) can swap them by name. The tracker does the stages before the filter (axis remap, input
// rules, rest detection, rest bias removal); a filter propagates and corrects q_world_body.

#include "imud/fusion/estimate.hpp"
#include "imud/fusion/imu_sample.hpp"
#include "imud/fusion/rotation.hpp"

#include <cstdint>
#include <optional>
#include <string_view>

namespace imud::fusion {

/// One step of filter input, in the body frame, bias from rest already removed.
struct FilterStep {
  double dt_s = 0.0;                  // interval ending at this sample; 0: nothing to propagate
  Vec3 omega_body_rad_s = Vec3::Zero();
  const Vec3* accel_m_s2 = nullptr;   // nullptr when absent or unusable for this sample
  const Vec3* mag_uT = nullptr;       // nullptr when absent or unusable for this sample
  bool at_rest = false;
  /// The gyro repeats its previous reading (no new reading): a filter that can integrates the next
  /// new one over the time since the last; omega_body_rad_s is that last reading.
  bool gyro_held = false;
  /// The accelerometer repeats its previous reading (accel_m_s2 is then nullptr): a slower sensor,
  /// not a missing one.
  bool accel_held = false;
  /// Bit i: gyro axis i is at its rail; its rate is a lower bound.
  unsigned gyro_clipped_axes = 0;
  /// Rows were lost before this one (InputGuard's long step): the rate over dt_s is bridged from the
  /// last new gyro reading to this one, and the accelerometer and magnetometer readings stand for
  /// reading_dt_s, not for the time lost.
  bool long_step = false;
  double reading_dt_s = 0.0;  // the nominal interval on a long step
  /// The interval this row's accelerometer and magnetometer readings stand for.
  double readings_dt_s() const { return long_step ? reading_dt_s : dt_s; }
};

class OrientationFilter {
 public:
  virtual ~OrientationFilter() = default;

  virtual std::string_view name() const = 0;
  /// Sets the orientation and starts over (start-up phase, references, integrator history).
  virtual void initialize(const Quat& q_world_body) = 0;
  virtual void update(const FilterStep& step) = 0;
  virtual const Quat& q_world_body() const = 0;
  /// After a gap: the orientation is kept, history that no longer applies is dropped.
  virtual void restart_after_gap() = 0;
  /// The magnetometer calibration changed (an online estimate became ready): the field the filter
  /// learnt to expect (norm, dip) is no longer the one it will see.
  virtual void field_calibration_changed() {}
  /// Gyro bias the filter estimates itself, on top of the rest estimate [rad/s, body].
  virtual Vec3 filter_bias_rad_s() const { return Vec3::Zero(); }
  /// kStatusAccelRejected / kStatusMagDisturbed / kStatusInitializing bits of the last update.
  virtual std::uint32_t status() const { return 0; }
  /// Standard deviations of roll, pitch and heading after the last update, for a filter that
  /// models them; nullopt (the default) for one that does not.
  virtual std::optional<OrientationStd> orientation_std() const { return std::nullopt; }
};

/// Orientation whose body up axis is along the measured specific force (at rest it points up) and
/// whose heading is zero: the shortest rotation taking that axis to world z. Identity for a zero
/// vector.
Quat orientation_from_gravity(const Vec3& accel_body_m_s2);
/// Tilt from the accelerometer, heading from the magnetometer's horizontal part: magnetic north
/// along world +y (ENU). Falls back to orientation_from_gravity when the field is (nearly) vertical.
Quat orientation_from_gravity_and_field(const Vec3& accel_body_m_s2, const Vec3& mag_body_uT);

/// Gravity-free acceleration in the world frame: R(q_world_body) f_body − (0, 0, g) for the
/// measured specific force f (what an accelerometer reads: +g up at rest), g = kStandardGravity_m_s2.
Vec3 gravity_free_accel_world(const Quat& q_world_body, const Vec3& accel_body_m_s2);

}  // namespace imud::fusion
