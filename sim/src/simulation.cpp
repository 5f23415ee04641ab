#include "imud/sim/simulation.hpp"

#include <cmath>
#include <numbers>

namespace imud::sim {

namespace {
bool active(std::int64_t t_ns, std::int64_t start_ns, const std::optional<std::int64_t>& duration_ns) {
  return t_ns >= start_ns && (!duration_ns || t_ns < start_ns + *duration_ns);
}
}  // namespace

Simulation::Simulation(Scenario scenario)
    : scenario_(std::move(scenario)),
      body_(scenario_.mass_kg, scenario_.inertia_body_kg_m2),
      imu_(scenario_.imu),
      force_point_body_m_(scenario_.forces.size()) {
  state_.x_world_m = scenario_.position_world_m;
  state_.q_world_body = scenario_.q_world_body.normalized();
  state_.P_world_kg_m_s = scenario_.pivot ? Vec3::Zero() : Vec3(scenario_.mass_kg * scenario_.velocity_world_m_s);
  state_.L_world_kg_m2_s = body_.angular_momentum_world(state_.q_world_body, scenario_.omega_world_rad_s);
  prev_state_ = state_;
  wrench_fn_ = [this](std::int64_t t, const RigidBodyState& s) { return wrench(t, s); };
  next_sample_ns_ = imu_.next_sample_time_ns();
  anchor_forces_starting_before(1);  // forces already on at t = 0 act on the t = 0 sample
  sample_due_measurements();  // the sample at t = 0
}

bool Simulation::finished() const { return scenario_.duration_ns && t_ns_ >= *scenario_.duration_ns; }

void Simulation::anchor_forces_starting_before(std::int64_t t_end_ns) {
  // A force whose window opens during this step gets its point fixed in the body now, from the
  // state at the start of the step (the point is given in world coordinates "at the time it starts").
  const Mat3 R = fusion::to_matrix(state_.q_world_body);
  for (std::size_t i = 0; i < scenario_.forces.size(); ++i) {
    const ForceSpec& f = scenario_.forces[i];
    if (force_point_body_m_[i] || f.start_ns >= t_end_ns) continue;
    const Vec3 point_world = f.point_world_m.value_or(state_.x_world_m);
    force_point_body_m_[i] = R.transpose() * (point_world - state_.x_world_m);
  }
}

void Simulation::step() {
  if (finished()) return;
  std::int64_t h_ns = scenario_.step_ns;
  if (scenario_.duration_ns) h_ns = std::min(h_ns, *scenario_.duration_ns - t_ns_);
  anchor_forces_starting_before(t_ns_ + h_ns);
  prev_state_ = state_;
  prev_t_ns_ = t_ns_;
  state_ = integrate_step(scenario_.integrator, body_, state_, t_ns_, h_ns, wrench_fn_);
  if (scenario_.pivot) {
    // The pivot's reaction already cancels the net force; this only removes rounding.
    state_.x_world_m = scenario_.position_world_m;
    state_.P_world_kg_m_s.setZero();
  }
  t_ns_ += h_ns;
  ++steps_;
  sample_due_measurements();
}

Wrench Simulation::wrench(std::int64_t t_ns, const RigidBodyState& s) const {
  Wrench w;
  w.force_world_N = scenario_.mass_kg * scenario_.gravity_world_m_s2;
  const Mat3 R = fusion::to_matrix(s.q_world_body.normalized());
  for (std::size_t i = 0; i < scenario_.forces.size(); ++i) {
    const ForceSpec& f = scenario_.forces[i];
    if (!active(t_ns, f.start_ns, f.duration_ns)) continue;
    w.force_world_N += f.force_world_N;
    // τ = (r − x) × F with r the body-fixed point carried along by the rotation.
    const Vec3 lever_world = R * force_point_body_m_[i].value_or(Vec3::Zero());
    w.torque_world_N_m += lever_world.cross(f.force_world_N);
  }
  for (const TorqueSpec& tq : scenario_.torques) {
    if (!active(t_ns, tq.start_ns, tq.duration_ns)) continue;
    double gain = 1.0;
    if (tq.frequency_hz > 0.0) {
      const double since_start_s = static_cast<double>(t_ns - tq.start_ns) * 1e-9;
      gain = std::sin(2.0 * std::numbers::pi * tq.frequency_hz * since_start_s + tq.phase_rad);
    }
    w.torque_world_N_m += gain * (tq.body_frame ? Vec3(R * tq.torque_N_m) : tq.torque_N_m);
  }
  if (scenario_.spring) {
    const Quat error = s.q_world_body.normalized() * scenario_.q_world_body.conjugate();
    w.torque_world_N_m += -scenario_.spring->stiffness_N_m_rad * fusion::log_rotation_vector(error) -
                          scenario_.spring->damping_N_m_s_rad * body_.omega_world_rad_s(s);
  }
  if (scenario_.pivot) w.force_world_N.setZero();
  return w;
}

TrueImuSignals Simulation::true_signals(std::int64_t t_ns, const RigidBodyState& s) const {
  const Mat3 R = fusion::to_matrix(s.q_world_body.normalized());
  const Vec3 a_world = wrench(t_ns, s).force_world_N / scenario_.mass_kg;
  TrueImuSignals truth;
  truth.omega_body_rad_s = body_.omega_body_rad_s(s);
  truth.specific_force_body_m_s2 = R.transpose() * (a_world - scenario_.gravity_world_m_s2);
  truth.mag_body_uT = R.transpose() * scenario_.imu.magnetic_field_world_uT;
  return truth;
}

RigidBodyState Simulation::interpolate(std::int64_t t_ns) const {
  if (t_ns >= t_ns_ || t_ns_ == prev_t_ns_) return state_;
  if (t_ns <= prev_t_ns_) return prev_state_;
  const double a = static_cast<double>(t_ns - prev_t_ns_) / static_cast<double>(t_ns_ - prev_t_ns_);
  RigidBodyState s;
  s.x_world_m = (1.0 - a) * prev_state_.x_world_m + a * state_.x_world_m;
  s.P_world_kg_m_s = (1.0 - a) * prev_state_.P_world_kg_m_s + a * state_.P_world_kg_m_s;
  s.L_world_kg_m2_s = (1.0 - a) * prev_state_.L_world_kg_m2_s + a * state_.L_world_kg_m2_s;
  s.q_world_body = fusion::slerp(prev_state_.q_world_body, state_.q_world_body, a);
  return s;
}

std::int64_t Simulation::mean_point_ns(int j) const {
  const std::int64_t span_ns = next_sample_ns_ - *interval_start_ns_;
  return *interval_start_ns_ + span_ns * j / scenario_.imu.interval_mean_points;
}

void Simulation::add_due_mean_points() {
  const int n = scenario_.imu.interval_mean_points;
  if (n <= 0 || !interval_start_ns_) return;
  for (; mean_points_added_ < n; ++mean_points_added_) {
    const std::int64_t t = mean_point_ns(mean_points_added_ + 1);
    if (t > t_ns_) break;
    const TrueImuSignals point = true_signals(t, interpolate(t));
    mean_sum_.omega_body_rad_s += point.omega_body_rad_s;
    mean_sum_.specific_force_body_m_s2 += point.specific_force_body_m_s2;
    mean_sum_.mag_body_uT += point.mag_body_uT;
  }
}

void Simulation::sample_due_measurements() {
  // Interval means: every point is added during the step whose two states bracket it (interpolate
  // is exact only there), so the points are added as the steps pass, not when the sample is due.
  const int n = scenario_.imu.interval_mean_points;
  add_due_mean_points();
  while (next_sample_ns_ <= t_ns_) {
    TrueImuSignals truth;
    if (n > 0 && interval_start_ns_) {
      const double inv_n = 1.0 / n;
      truth.omega_body_rad_s = inv_n * mean_sum_.omega_body_rad_s;
      truth.specific_force_body_m_s2 = inv_n * mean_sum_.specific_force_body_m_s2;
      truth.mag_body_uT = inv_n * mean_sum_.mag_body_uT;
    } else {
      truth = true_signals(next_sample_ns_, interpolate(next_sample_ns_));
    }
    ImuRow row{imu_.measure(next_sample_ns_, truth), interpolate(next_sample_ns_).q_world_body.normalized()};
    pending_.push_back(row);
    if (imu_.duplicate_row()) pending_.push_back(row);
    interval_start_ns_ = next_sample_ns_;
    next_sample_ns_ = imu_.next_sample_time_ns();
    mean_points_added_ = 0;
    mean_sum_ = TrueImuSignals{};
    add_due_mean_points();  // the next interval's points inside this step
  }
}

std::optional<fusion::ImuSample> Simulation::next_imu_sample() {
  if (pending_.empty()) return std::nullopt;
  fusion::ImuSample s = pending_.front().sample;
  pending_.pop_front();
  return s;
}

std::optional<fusion::ImuSample> Simulation::advance_to_next_imu_sample() {
  while (pending_.empty() && !finished()) step();
  return next_imu_sample();
}

std::optional<ImuRow> Simulation::advance_to_next_imu_row() {
  while (pending_.empty() && !finished()) step();
  if (pending_.empty()) return std::nullopt;
  ImuRow row = pending_.front();
  pending_.pop_front();
  return row;
}

}  // namespace imud::sim
