#pragma once
// "gyro": strapdown integration only. The tracker removes the rest bias before it; nothing corrects
// drift, so it shows what the integrator alone does.

#include "imud/fusion/filter.hpp"
#include "imud/fusion/integrators.hpp"
#include "imud/fusion/rotation.hpp"

namespace imud::fusion {

class GyroFilter final : public OrientationFilter {
 public:
  explicit GyroFilter(IntegratorKind integrator = IntegratorKind::coning) : integrator_(integrator) {}

  std::string_view name() const override { return "gyro"; }
  void initialize(const Quat& q_world_body) override {
    q_world_body_ = q_world_body.normalized();
    q_at_gyro_ = q_world_body_;
    gyro_elapsed_s_ = 0.0;
    has_last_rate_ = false;
    line_.reset();
    lost_rows_ = LostRowsBridge{};
    integrator_.reset();
  }
  /// A held row (no new reading) is predicted from the last new reading with its rate (interval
  /// means, the exponential integrator: along the line through the last two, HeldRateLine); the
  /// next new reading is integrated over the whole time since the last one; rows lost are bridged
  /// from the readings at both ends (bridge_lost_rows).
  void update(const FilterStep& step) override {
    const bool interval_means = integrator_.kind() == IntegratorKind::exponential;
    gyro_elapsed_s_ += step.dt_s;
    if (step.gyro_held) {
      const Vec3 rotation = interval_means ? line_.rotation_rad(step.omega_body_rad_s, gyro_elapsed_s_)
                                           : Vec3(step.omega_body_rad_s * gyro_elapsed_s_);
      q_world_body_ = (q_at_gyro_ * exp_rotation_vector(rotation)).normalized();
      return;
    }
    if (gyro_elapsed_s_ > 0.0 && step.long_step && has_last_rate_) {
      q_at_gyro_ = bridge_lost_rows(q_at_gyro_, last_rate_, line_, step.omega_body_rad_s, gyro_elapsed_s_,
                                    step.reading_dt_s, &lost_rows_);
    } else if (gyro_elapsed_s_ > 0.0) {
      q_at_gyro_ = integrator_.step(q_at_gyro_, step.omega_body_rad_s, gyro_elapsed_s_);
      q_at_gyro_ = close_lost_rows_bridge(lost_rows_, q_at_gyro_, step.omega_body_rad_s * gyro_elapsed_s_,
                                          step.omega_body_rad_s, gyro_elapsed_s_);
    } else {
      integrator_.set_previous_rate(step.omega_body_rad_s);
      lost_rows_.open = false;
    }
    if (interval_means) line_.new_reading(step.omega_body_rad_s, has_last_rate_ ? &last_rate_ : nullptr, gyro_elapsed_s_, step.long_step);
    gyro_elapsed_s_ = 0.0;
    last_rate_ = step.omega_body_rad_s;
    has_last_rate_ = true;
    q_world_body_ = q_at_gyro_;
  }
  const Quat& q_world_body() const override { return q_world_body_; }
  void restart_after_gap() override {
    integrator_.reset();
    line_.reset();  // no line across the gap
    lost_rows_.open = false;
    q_at_gyro_ = q_world_body_;
    gyro_elapsed_s_ = 0.0;
  }

 private:
  Integrator integrator_;
  Quat q_world_body_ = Quat::Identity();  // published (predicted on a held row)
  Quat q_at_gyro_ = Quat::Identity();     // at the last new reading
  double gyro_elapsed_s_ = 0.0;           // since the last new reading
  Vec3 last_rate_ = Vec3::Zero();         // the last new reading
  bool has_last_rate_ = false;
  HeldRateLine line_;                     // interval means: held rows' rate and the bridge over lost rows
  LostRowsBridge lost_rows_;              // the last long step's bridge, until the next reading
};

}  // namespace imud::fusion
