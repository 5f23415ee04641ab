// The simulator (sim/) as arrays: the body's true state at every integrator step (t = 0 included,
// as `imuctl sim --truth` writes it) and the IMU samples (`imuctl sim --imu`).
#include "arrays.hpp"
#include "bindings.hpp"

#include "imud/formats/valid_range.hpp"
#include "imud/sim/builtin_scenarios.hpp"
#include "imud/sim/simulation.hpp"

#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <optional>
#include <vector>

namespace py = pybind11;

namespace imud::python {

namespace {

/// `text_or_name`: TOML text (it has a newline or '='), a built-in's name or a scenario file.
sim::Scenario scenario_from(const std::string& text_or_name) {
  if (text_or_name.find_first_of("\n=") != std::string::npos) return sim::parse_scenario(text_or_name, "<string>");
  return sim::load_scenario(text_or_name);
}

py::dict simulate(const std::string& scenario_text, std::optional<double> duration_s, std::optional<std::uint64_t> seed,
                  std::optional<double> rate_hz, bool ideal) {
  sim::Scenario scenario = scenario_from(scenario_text);
  if (duration_s) {
    if (const auto error = formats::range_error("duration", *duration_s, sim::kScenarioDurationRange_s))
      throw py::value_error(*error);
    scenario.duration_ns = static_cast<std::int64_t>(std::llround(*duration_s * 1e9));
  }
  if (!scenario.duration_ns)
    throw py::value_error(scenario.name + ": the scenario runs forever; give duration=SECONDS");
  if (seed) scenario.imu.seed = *seed;
  if (rate_hz) {
    if (const auto error = formats::range_error("rate_hz", *rate_hz, sim::kImuRateRange_Hz))
      throw py::value_error(*error);
    scenario.imu.rate_hz = *rate_hz;
  }
  if (ideal) scenario.imu.ideal = true;
  const bool with_mag = scenario.imu.with_mag;

  sim::Simulation sim(std::move(scenario));
  std::vector<std::int64_t> truth_t, imu_t;
  std::vector<Eigen::Vector3d> position, velocity, omega, gyr, acc, mag;
  std::vector<Eigen::Vector4d> quat;
  const Eigen::Vector3d nan3 = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  auto record = [&] {
    const auto& s = sim.state();
    truth_t.push_back(sim.time_ns());
    position.push_back(s.x_world_m);
    quat.emplace_back(s.q_world_body.w(), s.q_world_body.x(), s.q_world_body.y(), s.q_world_body.z());
    omega.push_back(sim.omega_body_rad_s());
    while (auto sample = sim.next_imu_sample()) {
      imu_t.push_back(sample->timestamp_ns);
      gyr.push_back(sample->gyro_rad_s);
      acc.push_back(sample->accel_m_s2 ? *sample->accel_m_s2 : nan3);
      mag.push_back(sample->mag_uT ? *sample->mag_uT : nan3);
    }
  };
  {
    py::gil_scoped_release unlocked;
    record();
    while (!sim.finished()) {
      sim.step();
      record();
    }
  }
  py::dict truth;
  truth["timestamps_ns"] = int64_array(truth_t);
  truth["position"] = vector_rows(position);
  truth["quat"] = vector_rows(quat);
  truth["omega_body"] = vector_rows(omega);
  py::dict imu;
  imu["timestamps_ns"] = int64_array(imu_t);
  imu["gyr"] = vector_rows(gyr);
  imu["acc"] = vector_rows(acc);
  imu["mag"] = with_mag ? py::object(vector_rows(mag)) : py::none();
  py::dict d;
  d["truth"] = truth;
  d["imu"] = imu;
  return d;
}

}  // namespace

void bind_simulate(py::module_& m) {
  m.def("simulate", &simulate, py::arg("scenario"), py::arg("duration") = py::none(), py::arg("seed") = py::none(),
        py::arg("rate_hz") = py::none(), py::arg("ideal") = false);
  m.def("builtin_scenarios", &sim::builtin_scenario_names);
}

}  // namespace imud::python
