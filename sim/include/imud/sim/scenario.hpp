#pragma once
// A scenario: the body, the world, what pushes it, how to integrate, and the IMU on it. Loaded from
// TOML (see parse_scenario for the keys) or taken from the built-ins (builtin_scenarios.hpp).

#include "imud/sim/imu_model.hpp"
#include "imud/sim/integrators.hpp"
#include "imud/formats/valid_range.hpp"

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace imud::sim {

/// A force with a constant world-frame direction, applied during [start, start + duration).
/// Its application point is given in the world frame at the moment the force starts and from then on
/// is fixed in the body (converted to body coordinates at start): a push on a spinning body's rim
/// keeps pushing the same material point. Without a point the force acts at the centre of mass.
struct ForceSpec {
  Vec3 force_world_N = Vec3::Zero();
  std::optional<Vec3> point_world_m;
  std::int64_t start_ns = 0;
  std::optional<std::int64_t> duration_ns;  // nullopt: until the end
};

/// A pure torque during [start, start + duration), in the world frame or (body_frame) the body's,
/// optionally sinusoidal: τ(t) = vector · sin(2π f (t − start) + phase) when frequency_hz > 0.
struct TorqueSpec {
  Vec3 torque_N_m = Vec3::Zero();
  bool body_frame = false;
  double frequency_hz = 0.0;
  double phase_rad = 0.0;
  std::int64_t start_ns = 0;
  std::optional<std::int64_t> duration_ns;
};

/// Torsional spring-damper pulling the body back to its initial orientation:
/// τ = −stiffness · log(q q₀⁻¹) − damping · ω_world. Keeps scripted wobbles bounded forever.
struct SpringSpec {
  double stiffness_N_m_rad = 0.0;
  double damping_N_m_s_rad = 0.0;
};

struct Scenario {
  std::string name;  // file path or built-in name, for messages

  double mass_kg = 1.0;
  Mat3 inertia_body_kg_m2 = 0.4 * Mat3::Identity();
  Vec3 position_world_m = Vec3::Zero();
  Quat q_world_body = Quat::Identity();
  Vec3 velocity_world_m_s = Vec3::Zero();
  Vec3 omega_world_rad_s = Vec3::Zero();
  /// Held at its position: a frictionless pivot at the centre of mass cancels every net force, so
  /// only rotation evolves (a sensor turned in place; the accelerometer then reads −g).
  bool pivot = false;

  /// World ENU, gravity along −z (docs/design.md); a scenario may choose another frame (the lecture's y up).
  Vec3 gravity_world_m_s2{0.0, 0.0, -fusion::kStandardGravity_m_s2};

  std::vector<ForceSpec> forces;
  std::vector<TorqueSpec> torques;
  std::optional<SpringSpec> spring;

  IntegratorMethod integrator = IntegratorMethod::rk4;
  std::int64_t step_ns = 1'000'000;  // 1 ms
  std::optional<std::int64_t> duration_ns;  // nullopt: runs forever

  ImuParams imu;
};

/// A scenario that cannot be used: what() is "SOURCE: KEY: what is wrong" or, for TOML syntax,
/// "SOURCE:LINE:COLUMN: what is wrong".
/// Valid ranges shared with imuctl sim's options (--rate, --duration) and sim: URIs; the others are in
/// scenario.cpp. A rate's period and a duration must be whole nanoseconds well inside int64.
inline constexpr formats::ValidRange kImuRateRange_Hz = formats::closed(0.01, 1e5);
inline constexpr formats::ValidRange kScenarioDurationRange_s = formats::closed(1e-6, 1e9);

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses TOML text. `source` names it in messages (a path, or "builtin:NAME"). Every key is
/// checked: unknown keys (typos) are errors. Throws ScenarioError.
///
///   [body]        mass (kg, > 0, required), inertia (kg m², required: 3 principal moments or a
///                 symmetric positive definite 3x3 array; physical: each moment ≤ sum of the others),
///                 position (m), orientation (q_world_body [w, x, y, z]; normalized if its norm is
///                 within 1e-3 of 1, rejected otherwise: a far-off norm is a typo, not a rotation),
///                 velocity (m/s), angular_velocity (rad/s, world frame), pivot (bool)
///   [world]       gravity (m/s²)
///   [[force]]     vector (N, world, required), point (m, world at start), start (s), duration
///                 (s, or "forever")
///   [[torque]]    vector (N m, required), frame ("world" | "body"), frequency (Hz), phase (deg),
///                 start (s), duration (s or "forever")
///   [spring]      stiffness (N m/rad), damping (N m s/rad)
///   [integrator]  method ("explicit-euler" | "semi-implicit-euler" | "rk4"), step (s)
///   [run]         duration (s; 0 or "forever": unbounded)
///   [imu]         rate (Hz), seed, ideal, timestamp_jitter (s), magnetometer (bool),
///                 magnetic_field (µT, world)
///   [imu.gyro] [imu.accel] [imu.mag]  noise_density, bias_random_walk, bias, scale_factor,
///                 misalignment (3x3, zero diagonal), range (one number or per axis), resolution
Scenario parse_scenario(std::string_view toml_text, const std::string& source);

/// Reads and parses a file; the message names the file.
Scenario load_scenario_file(const std::string& path);

}  // namespace imud::sim
