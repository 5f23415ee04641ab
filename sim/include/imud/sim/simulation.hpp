#pragma once
// Runs a scenario: integrates the rigid body step by step and samples the IMU on it.
//
// Sampling: the IMU has its own clock (ImuModel::next_sample_time_ns), independent of the integrator
// step. After every step, each sample due in (t_prev, t_now] is measured on the body state
// interpolated at its instant: x, P and L linearly, q by SLERP, ω from the interpolated q and L.
// When the sample period is a multiple of the step (the built-ins: 200 Hz on 1 ms), sample instants
// fall on steps and the interpolation returns the integrated state exactly. The specific force uses
// the net force at the sample instant (forces are known functions of time, not interpolated).

#include "imud/fusion/imu_sample.hpp"
#include "imud/sim/imu_model.hpp"
#include "imud/sim/integrators.hpp"
#include "imud/sim/rigid_body.hpp"
#include "imud/sim/scenario.hpp"

#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

namespace imud::sim {

/// A row of IMU output with the truth it was measured on.
struct ImuRow {
  fusion::ImuSample sample;
  Quat q_world_body_true = Quat::Identity();  // the body's orientation at the row's instant
};

class Simulation {
 public:
  /// Throws std::invalid_argument when the scenario's body or IMU is invalid.
  explicit Simulation(Scenario scenario);
  // The wrench callback captures `this`.
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// One integrator step; the last step of a bounded run is shortened to end exactly at its duration.
  /// Does nothing once finished().
  void step();
  /// A bounded run has reached its duration (never true for an unbounded one).
  bool finished() const;

  std::int64_t time_ns() const { return t_ns_; }
  std::int64_t step_count() const { return steps_; }
  const RigidBodyState& state() const { return state_; }
  const RigidBody& body() const { return body_; }
  const Scenario& scenario() const { return scenario_; }
  Vec3 omega_world_rad_s() const { return body_.omega_world_rad_s(state_); }
  Vec3 omega_body_rad_s() const { return body_.omega_body_rad_s(state_); }

  /// The next IMU sample taken at or before time_ns(), oldest first; nullopt when none is pending.
  std::optional<fusion::ImuSample> next_imu_sample();
  /// Steps until a sample is due and returns it; nullopt when a bounded run ends first.
  std::optional<fusion::ImuSample> advance_to_next_imu_sample();
  /// The same, with the true orientation at the row's instant (a duplicated row carries its
  /// original's instant and truth).
  std::optional<ImuRow> advance_to_next_imu_row();

  /// Net force and torque about the centre of mass at t in state s (gravity, forces, torques, spring;
  /// with a pivot the net force is zero).
  Wrench wrench(std::int64_t t_ns, const RigidBodyState& s) const;
  /// What a perfect IMU reads at t in state s.
  TrueImuSignals true_signals(std::int64_t t_ns, const RigidBodyState& s) const;

 private:
  void anchor_forces_starting_before(std::int64_t t_end_ns);
  RigidBodyState interpolate(std::int64_t t_ns) const;
  void sample_due_measurements();
  /// Interval means: the instant of point j (1..N) of the interval ending at next_sample_ns_.
  std::int64_t mean_point_ns(int j) const;
  /// Adds the interval's points up to time_ns() (each while its step's states bracket it).
  void add_due_mean_points();

  Scenario scenario_;
  RigidBody body_;
  ImuModel imu_;
  RigidBodyState state_;
  RigidBodyState prev_state_;
  std::int64_t t_ns_ = 0;
  std::int64_t prev_t_ns_ = 0;
  std::int64_t steps_ = 0;
  std::vector<std::optional<Vec3>> force_point_body_m_;  // set when each force starts
  std::int64_t next_sample_ns_ = 0;
  // Interval means (ImuParams::interval_mean_points): the interval's start and the sum so far.
  std::optional<std::int64_t> interval_start_ns_;
  int mean_points_added_ = 0;
  TrueImuSignals mean_sum_;
  std::deque<ImuRow> pending_;
  WrenchFunction wrench_fn_;
};

}  // namespace imud::sim
