#pragma once
// "gyro": strapdown integration only. The tracker removes the rest bias before it; nothing corrects
// drift, so it shows what the integrator alone does.

#include "imud/fusion/filter.hpp"
#include "imud/fusion/integrators.hpp"

namespace imud::fusion {

class GyroFilter final : public OrientationFilter {
 public:
  explicit GyroFilter(IntegratorKind integrator = IntegratorKind::coning) : integrator_(integrator) {}

  std::string_view name() const override { return "gyro"; }
  void initialize(const Quat& q_world_body) override {
    q_world_body_ = q_world_body.normalized();
    integrator_.reset();
  }
  void update(const FilterStep& step) override {
    if (step.dt_s > 0.0)
      q_world_body_ = integrator_.step(q_world_body_, step.omega_body_rad_s, step.dt_s);
    else
      integrator_.set_previous_rate(step.omega_body_rad_s);
  }
  const Quat& q_world_body() const override { return q_world_body_; }
  void restart_after_gap() override { integrator_.reset(); }

 private:
  Integrator integrator_;
  Quat q_world_body_ = Quat::Identity();
};

}  // namespace imud::fusion
