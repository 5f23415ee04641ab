// TOML scenario files. Every table is read through a KeyReader that remembers which keys were used,
// so that a key nobody asked for (a typo) is reported by name instead of silently ignored.

#include "imud/sim/scenario.hpp"

#include "imud/formats/regular_file.hpp"
#include "imud/formats/valid_range.hpp"

#include <Eigen/Eigenvalues>
#include <toml++/toml.h>

#include <cmath>
#include <numbers>
#include <set>
#include <sstream>

namespace imud::sim {

namespace {

using formats::above;
using formats::closed;

// Physical bounds (README, "Limits"): from a gram-sized sensor board to a car, and motions an IMU can
// measure. Outside them the integrator overflows or the IMU saturates on every sample (no attitude).
constexpr formats::ValidRange kMassRange_kg = closed(1e-4, 1e4);
constexpr formats::ValidRange kInertiaRange_kg_m2 = closed(1e-10, 1e4);  // a 0.1 g chip (1e-10) to a car
constexpr formats::ValidRange kForceRange_N = closed(0, 1e6);
constexpr formats::ValidRange kTorqueRange_N_m = closed(0, 1e6);
// What the forces and torques may do to the body: 1000 g, and 1e4 rad/s² (0 to 1000 rad/s in 0.1 s).
constexpr formats::ValidRange kAccelRange_m_s2 = closed(0, 1e4);
constexpr formats::ValidRange kAngularAccelRange_rad_s2 = closed(0, 1e4);
constexpr formats::ValidRange kSpeedRange_m_s = closed(0, 1e4);
constexpr formats::ValidRange kAngularRateRange_rad_s = closed(0, 1e3);
constexpr formats::ValidRange kPositionRange_m = closed(0, 1e7);
constexpr formats::ValidRange kGravityRange_m_s2 = closed(0, 1e3);
constexpr formats::ValidRange kFieldRange_uT = closed(0, 1e4);
constexpr formats::ValidRange kSpringRange = closed(0, 1e6);      // N·m/rad and N·m·s/rad
constexpr formats::ValidRange kFrequencyRange_Hz = closed(0, 1e4);
constexpr formats::ValidRange kStepRange_s = closed(1e-9, 1);
constexpr formats::ValidRange kJitterRange_s = closed(0, 1);
constexpr formats::ValidRange kProbabilityRange = closed(0, 0.5);  // a row written twice
// Sensor errors and ranges in the sensor's unit (rad/s, m/s², µT; per √Hz for densities).
constexpr formats::ValidRange kSensorErrorRange = closed(0, 1e3);
constexpr formats::ValidRange kSensorRange = above(0, 1e6);

std::string format_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}

std::optional<double> as_number(const toml::node& n) {
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  if (const auto* f = n.as_floating_point()) return f->get();
  return std::nullopt;
}

class KeyReader {
 public:
  KeyReader(const toml::table& table, const std::string& source, std::string prefix)
      : table_(table), source_(source), prefix_(std::move(prefix)) {}

  [[noreturn]] void fail(std::string_view key, const std::string& what, const toml::node* at = nullptr) const {
    std::string msg = source_ + ": " + path(key) + ": " + what;
    if (at && at->source().begin.line > 0) msg += " (line " + std::to_string(at->source().begin.line) + ")";
    throw ScenarioError(msg);
  }

  std::string path(std::string_view key) const {
    return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
  }

  const toml::node* get(std::string_view key) {
    used_.insert(std::string(key));
    return table_.get(key);
  }

  const toml::node& require(std::string_view key) {
    const toml::node* n = get(key);
    if (!n) fail(key, "missing (required)");
    return *n;
  }

  double number_at(std::string_view key, const toml::node& n) const {
    const auto v = as_number(n);
    if (!v) fail(key, "must be a number, got " + type_name(n), &n);
    if (!std::isfinite(*v)) fail(key, "must be finite, got " + format_number(*v), &n);
    return *v;
  }

  std::optional<double> number(std::string_view key) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    return number_at(key, *n);
  }

  [[noreturn]] void fail_range(const std::string& range_error, const toml::node* at) const {
    std::string msg = source_ + ": " + range_error;
    if (at && at->source().begin.line > 0) msg += " (line " + std::to_string(at->source().begin.line) + ")";
    throw ScenarioError(msg);
  }

  /// `value` (read from `key`, or derived from it) must lie in `range`.
  void check(std::string_view key, double value, const formats::ValidRange& range, const toml::node* at) const {
    if (const auto error = formats::range_error(path(key), value, range)) fail_range(*error, at);
  }

  std::optional<double> number_in(std::string_view key, const formats::ValidRange& range) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    const double v = number_at(key, *n);
    check(key, v, range, n);
    return v;
  }

  /// A vector whose length lies in `range` (the message names the length: "|key|").
  std::optional<Vec3> vec3_in(std::string_view key, const formats::ValidRange& range) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    const Vec3 v = vec3_at(key, *n);
    if (const auto error = formats::range_error("|" + path(key) + "|", v.stableNorm(), range)) fail_range(*error, n);
    return v;
  }

  std::optional<bool> boolean(std::string_view key) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    const auto* b = n->as_boolean();
    if (!b) fail(key, "must be true or false, got " + type_name(*n), n);
    return b->get();
  }

  std::optional<std::string> string(std::string_view key) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    const auto* s = n->as_string();
    if (!s) fail(key, "must be a string, got " + type_name(*n), n);
    return s->get();
  }

  std::vector<double> numbers_at(std::string_view key, const toml::node& n, std::size_t count) const {
    const auto* a = n.as_array();
    const std::string expect = "must be an array of " + std::to_string(count) + " numbers";
    if (!a) fail(key, expect + ", got " + type_name(n), &n);
    if (a->size() != count) fail(key, expect + ", got " + std::to_string(a->size()) + " elements", &n);
    std::vector<double> out;
    for (const auto& e : *a) {
      const auto v = as_number(e);
      if (!v) fail(key, expect + ", found " + type_name(e), &n);
      if (!std::isfinite(*v)) fail(key, "elements must be finite", &n);
      out.push_back(*v);
    }
    return out;
  }

  Vec3 vec3_at(std::string_view key, const toml::node& n) const {
    const auto v = numbers_at(key, n, 3);
    return {v[0], v[1], v[2]};
  }

  std::optional<Vec3> vec3(std::string_view key) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    return vec3_at(key, *n);
  }

  bool is_matrix(const toml::node& n) const {
    const auto* a = n.as_array();
    return a && !a->empty() && (*a)[0].is_array();
  }

  Mat3 mat3_at(std::string_view key, const toml::node& n) const {
    const auto* a = n.as_array();
    if (!a || a->size() != 3) fail(key, "must be a 3x3 array (3 rows of 3 numbers)", &n);
    Mat3 m;
    for (std::size_t r = 0; r < 3; ++r) {
      const auto row = numbers_at(key, (*a)[r], 3);
      for (std::size_t c = 0; c < 3; ++c) m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = row[c];
    }
    return m;
  }

  /// Seconds, or "forever" (nullopt). Also 0 → forever when `zero_is_forever`.
  std::optional<std::optional<std::int64_t>> duration(std::string_view key, bool zero_is_forever) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    if (const auto* s = n->as_string()) {
      if (s->get() == "forever") return std::optional<std::int64_t>{};
      fail(key, "must be a duration in seconds or \"forever\", got \"" + s->get() + "\"", n);
    }
    const double v = number_at(key, *n);
    if (v == 0.0 && zero_is_forever) return std::optional<std::int64_t>{};
    if (!(v > 0.0)) fail(key, "must be > 0 s (or \"forever\"), got " + format_number(v), n);
    return std::optional<std::int64_t>{seconds_to_ns(key, v, n)};
  }

  std::int64_t seconds_to_ns(std::string_view key, double s, const toml::node* n) const {
    check(key, s, formats::closed(-kScenarioDurationRange_s.max, kScenarioDurationRange_s.max), n);
    return static_cast<std::int64_t>(std::llround(s * 1e9));
  }

  std::optional<std::int64_t> time_ns(std::string_view key) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    const double v = number_at(key, *n);
    if (!(v >= 0.0)) fail(key, "must be >= 0 s, got " + format_number(v), n);
    return seconds_to_ns(key, v, n);
  }

  std::optional<KeyReader> subtable(std::string_view key) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    const auto* t = n->as_table();
    if (!t) fail(key, "must be a table ([" + path(key) + "]), got " + type_name(*n), n);
    return KeyReader(*t, source_, path(key));
  }

  /// Array of tables ([[key]]); each element gets the prefix key[i].
  std::vector<KeyReader> table_array(std::string_view key) {
    std::vector<KeyReader> out;
    const toml::node* n = get(key);
    if (!n) return out;
    const auto* a = n->as_array();
    if (!a || !a->is_array_of_tables())
      fail(key, "must be an array of tables ([[" + std::string(key) + "]]), got " + type_name(*n), n);
    for (std::size_t i = 0; i < a->size(); ++i)
      out.emplace_back(*(*a)[i].as_table(), source_, path(key) + "[" + std::to_string(i) + "]");
    return out;
  }

  /// Every key not asked for is a typo or a key of some other version: say which.
  void finish() const {
    for (const auto& [key, node] : table_) {
      if (!used_.count(std::string(key.str()))) fail(key.str(), "unknown key", &node);
    }
  }

 private:
  const toml::table& table_;
  const std::string& source_;
  std::string prefix_;
  std::set<std::string> used_;
};

void read_inertia(KeyReader& body, Scenario& sc) {
  const toml::node& n = body.require("inertia");
  Mat3 I;
  if (body.is_matrix(n)) {
    I = body.mat3_at("inertia", n);
    if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-9 * I.cwiseAbs().maxCoeff())
      body.fail("inertia", "a 3x3 inertia must be symmetric", &n);
  } else {
    const Vec3 moments = body.vec3_at("inertia", n);
    for (int i = 0; i < 3; ++i)
      if (!(moments(i) > 0.0))
        body.fail("inertia", "principal moments must be > 0, got " + format_number(moments(i)), &n);
    I = moments.asDiagonal();
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(I);
  const Vec3 m = eig.eigenvalues();  // ascending
  if (!(m(0) > 0.0)) body.fail("inertia", "must be positive definite", &n);
  body.check("inertia (smallest principal moment, kg m^2)", m(0), kInertiaRange_kg_m2, &n);
  body.check("inertia (largest principal moment, kg m^2)", m(2), kInertiaRange_kg_m2, &n);
  // A real mass distribution has I_max <= I_a + I_b (equality for a flat plate).
  if (m(2) > (m(0) + m(1)) * (1.0 + 1e-9))
    body.fail("inertia", "is not a physical inertia: the largest principal moment " + format_number(m(2)) +
                             " exceeds the sum of the other two",
              &n);
  sc.inertia_body_kg_m2 = I;
}

void read_body(KeyReader body, Scenario& sc) {
  const toml::node& mass_node = body.require("mass");
  const double mass = body.number_at("mass", mass_node);
  if (!(mass > 0.0)) body.fail("mass", "must be > 0, got " + format_number(mass), &mass_node);
  body.check("mass", mass, kMassRange_kg, &mass_node);
  sc.mass_kg = mass;
  read_inertia(body, sc);
  if (auto v = body.vec3_in("position", kPositionRange_m)) sc.position_world_m = *v;
  if (const toml::node* n = body.get("orientation")) {
    const auto wxyz = body.numbers_at("orientation", *n, 4);
    const Quat q(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
    if (std::abs(q.norm() - 1.0) > 1e-3)
      body.fail("orientation",
                "must be a unit quaternion [w, x, y, z] (norm within 1e-3 of 1), got norm " + format_number(q.norm()), n);
    sc.q_world_body = q.normalized();
  }
  if (auto v = body.vec3_in("velocity", kSpeedRange_m_s)) sc.velocity_world_m_s = *v;
  if (auto v = body.vec3_in("angular_velocity", kAngularRateRange_rad_s)) sc.omega_world_rad_s = *v;
  if (auto b = body.boolean("pivot")) sc.pivot = *b;
  if (sc.pivot && sc.velocity_world_m_s.norm() > 0.0)
    body.fail("velocity", "must be zero (or absent) when body.pivot = true");
  body.finish();
}

void read_forces(std::vector<KeyReader> tables, Scenario& sc) {
  for (auto& t : tables) {
    ForceSpec f;
    const toml::node& vector = t.require("vector");
    f.force_world_N = t.vec3_at("vector", vector);
    t.check("|vector| (N)", f.force_world_N.stableNorm(), kForceRange_N, &vector);
    t.check("|vector| / body.mass (m/s^2)", f.force_world_N.stableNorm() / sc.mass_kg, kAccelRange_m_s2, &vector);
    f.point_world_m = t.vec3_in("point", kPositionRange_m);
    if (auto s = t.time_ns("start")) f.start_ns = *s;
    if (auto d = t.duration("duration", false)) f.duration_ns = *d;
    t.finish();
    sc.forces.push_back(f);
  }
}

void read_torques(std::vector<KeyReader> tables, Scenario& sc) {
  for (auto& t : tables) {
    TorqueSpec tq;
    const toml::node& vector = t.require("vector");
    tq.torque_N_m = t.vec3_at("vector", vector);
    t.check("|vector| (N m)", tq.torque_N_m.stableNorm(), kTorqueRange_N_m, &vector);
    // The largest angular acceleration it can give: about the axis of the smallest moment.
    const double smallest_moment = Eigen::SelfAdjointEigenSolver<Mat3>(sc.inertia_body_kg_m2).eigenvalues()(0);
    t.check("|vector| / smallest moment of body.inertia (rad/s^2)", tq.torque_N_m.stableNorm() / smallest_moment,
            kAngularAccelRange_rad_s2, &vector);
    if (auto frame = t.string("frame")) {
      if (*frame == "body") tq.body_frame = true;
      else if (*frame != "world") t.fail("frame", "must be \"world\" or \"body\", got \"" + *frame + "\"");
    }
    if (auto f = t.number_in("frequency", kFrequencyRange_Hz)) tq.frequency_hz = *f;
    if (auto p = t.number("phase")) tq.phase_rad = *p * std::numbers::pi / 180.0;
    if (auto s = t.time_ns("start")) tq.start_ns = *s;
    if (auto d = t.duration("duration", false)) tq.duration_ns = *d;
    t.finish();
    sc.torques.push_back(tq);
  }
}

void read_sensor(KeyReader t, SensorErrorParams& p) {
  if (auto v = t.number_in("noise_density", kSensorErrorRange)) p.noise_density = *v;
  if (auto v = t.number_in("bias_random_walk", kSensorErrorRange)) p.bias_random_walk = *v;
  if (auto v = t.vec3_in("bias", kSensorErrorRange)) p.bias = *v;
  if (auto v = t.vec3("scale_factor")) p.scale_factor = *v;
  if (const toml::node* n = t.get("misalignment")) {
    p.misalignment = t.mat3_at("misalignment", *n);
    if (p.misalignment.diagonal().cwiseAbs().maxCoeff() > 0.0)
      t.fail("misalignment", "diagonal must be zero (per-axis gain errors go in scale_factor)", n);
  }
  if (const toml::node* n = t.get("range")) {
    if (n->is_array()) p.range = t.vec3_at("range", *n);
    else p.range = Vec3::Constant(t.number_at("range", *n));
    t.check("range (smallest)", p.range.minCoeff(), kSensorRange, n);
    t.check("range (largest)", p.range.maxCoeff(), kSensorRange, n);
  }
  if (auto v = t.number_in("resolution", kSensorErrorRange)) p.resolution = *v;
  if (const toml::node* n = t.get("hold")) {
    const auto* i = n->as_integer();
    if (!i || i->get() < 1 || i->get() > 1000) t.fail("hold", "must be an integer in 1..1000", n);
    p.hold = static_cast<int>(i->get());
  }
  t.finish();
}

void read_imu(KeyReader imu, Scenario& sc) {
  ImuParams& p = sc.imu;
  if (auto v = imu.number_in("rate", kImuRateRange_Hz)) p.rate_hz = *v;
  if (const toml::node* n = imu.get("seed")) {
    const auto* i = n->as_integer();
    if (!i || i->get() < 0) imu.fail("seed", "must be an integer >= 0", n);
    p.seed = static_cast<std::uint64_t>(i->get());
  }
  if (auto b = imu.boolean("ideal")) p.ideal = *b;
  if (auto v = imu.number_in("timestamp_jitter", kJitterRange_s)) p.timestamp_jitter_s = *v;
  if (auto v = imu.number_in("duplicate_rows", kProbabilityRange)) p.duplicate_row_probability = *v;
  if (auto b = imu.boolean("magnetometer")) p.with_mag = *b;
  if (const toml::node* n = imu.get("interval_mean_points")) {
    const auto* i = n->as_integer();
    if (!i || i->get() < 0 || i->get() > 1000) imu.fail("interval_mean_points", "must be an integer in 0..1000", n);
    p.interval_mean_points = static_cast<int>(i->get());
  }
  if (auto v = imu.vec3_in("magnetic_field", kFieldRange_uT)) p.magnetic_field_world_uT = *v;
  if (auto t = imu.subtable("gyro")) read_sensor(std::move(*t), p.gyro);
  if (auto t = imu.subtable("accel")) read_sensor(std::move(*t), p.accel);
  if (auto t = imu.subtable("mag")) read_sensor(std::move(*t), p.mag);
  imu.finish();
}

}  // namespace

Scenario parse_scenario(std::string_view toml_text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(source + ":" + std::to_string(e.source().begin.line) + ":" +
                        std::to_string(e.source().begin.column) + ": " + std::string(e.description()));
  }
  Scenario sc;
  sc.name = source;
  KeyReader top(root, source, "");
  auto body = top.subtable("body");
  if (!body) top.fail("body", "missing (required): a scenario needs a [body] with mass and inertia");
  read_body(std::move(*body), sc);
  if (auto world = top.subtable("world")) {
    if (auto g = world->vec3_in("gravity", kGravityRange_m_s2)) sc.gravity_world_m_s2 = *g;
    world->finish();
  }
  read_forces(top.table_array("force"), sc);
  read_torques(top.table_array("torque"), sc);
  if (auto spring = top.subtable("spring")) {
    SpringSpec s;
    if (auto v = spring->number_in("stiffness", kSpringRange)) s.stiffness_N_m_rad = *v;
    if (auto v = spring->number_in("damping", kSpringRange)) s.damping_N_m_s_rad = *v;
    spring->finish();
    sc.spring = s;
  }
  if (auto integ = top.subtable("integrator")) {
    if (auto m = integ->string("method")) {
      const auto method = integrator_from_name(*m);
      if (!method)
        integ->fail("method", "must be \"explicit-euler\", \"semi-implicit-euler\" or \"rk4\", got \"" + *m + "\"");
      sc.integrator = *method;
    }
    if (const toml::node* n = integ->get("step")) {
      const double h = integ->number_at("step", *n);
      integ->check("step", h, kStepRange_s, n);
      sc.step_ns = integ->seconds_to_ns("step", h, n);
      if (sc.step_ns < 1) integ->fail("step", "must be at least 1 ns", n);
    }
    integ->finish();
  }
  if (auto run = top.subtable("run")) {
    if (auto d = run->duration("duration", true)) sc.duration_ns = *d;
    run->finish();
  }
  if (auto imu = top.subtable("imu")) read_imu(std::move(*imu), sc);
  top.finish();
  return sc;
}

Scenario load_scenario_file(const std::string& path) {
  std::string text;
  try {
    text = formats::read_regular_file(path);  // not a device or a FIFO, read without end
  } catch (const std::exception& e) {
    throw ScenarioError(std::string(e.what()) + " (a scenario file)");
  }
  return parse_scenario(text, path);
}

}  // namespace imud::sim
