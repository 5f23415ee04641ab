// imuctl sim SCENARIO --truth OUT.tum [--imu OUT.csv]: runs a simulation scenario offline, writing
// the body's true pose at every integrator step (t = 0 included) and the simulated IMU samples.

#include "commands.hpp"
#include "option_range.hpp"
#include "cmd_sim_pty.hpp"

#include "imud/drivers/serial/serial_protocol.hpp"
#include "imud/formats/euroc_csv.hpp"
#include "imud/formats/tum_trajectory.hpp"
#include "imud/sim/builtin_scenarios.hpp"
#include "imud/sim/simulation.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <optional>
#include <string>

namespace {

struct SimOptions {
  std::string scenario;
  std::string truth_path;
  std::string imu_path;
  std::optional<double> duration_s;
  std::optional<std::uint64_t> seed;
  std::optional<double> rate_hz;
  bool ideal = false;
  bool list = false;
  std::string pty_protocol;  // --pty: the simulator as a serial device (cmd_sim_pty.cpp)
  std::string link_path;
};

void print_pose(const imud::sim::Simulation& sim) {
  const auto& s = sim.state();
  const auto& q = s.q_world_body;
  std::printf("t %.9f  x [%.9g %.9g %.9g]  q_world_body [w x y z] [%.12g %.12g %.12g %.12g]\n",
              static_cast<double>(sim.time_ns()) * 1e-9, s.x_world_m.x(), s.x_world_m.y(), s.x_world_m.z(),
              q.w(), q.x(), q.y(), q.z());
}

int run_sim(const SimOptions& o) {
  if (o.list) {
    for (const auto& name : imud::sim::builtin_scenario_names()) std::printf("%s\n", name.c_str());
    return 0;
  }
  if (o.scenario.empty()) {
    std::fprintf(stderr, "imuctl sim: give a SCENARIO (a built-in name or a .toml file; --list shows the built-ins)\n");
    return 2;
  }
  if (!o.pty_protocol.empty())
    return imud::imuctl::run_sim_pty({o.scenario, o.pty_protocol, o.link_path, o.duration_s, o.seed, o.rate_hz, o.ideal});
  imud::sim::Scenario scenario = imud::sim::load_scenario(o.scenario);
  if (o.duration_s) {
    scenario.duration_ns = static_cast<std::int64_t>(std::llround(*o.duration_s * 1e9));
  }
  if (!scenario.duration_ns)
    throw std::invalid_argument(o.scenario + ": the scenario runs forever; give --duration SECONDS");
  if (o.seed) scenario.imu.seed = *o.seed;
  if (o.rate_hz) scenario.imu.rate_hz = *o.rate_hz;
  if (o.ideal) scenario.imu.ideal = true;

  imud::sim::Simulation sim(scenario);
  std::unique_ptr<imud::formats::TumWriter> truth;
  if (!o.truth_path.empty())
    truth = std::make_unique<imud::formats::TumWriter>(
        o.truth_path, "imuctl sim " + o.scenario + ": true pose of the body (q_world_body), integrator " +
                          std::string(imud::sim::integrator_name(scenario.integrator)));
  std::unique_ptr<imud::formats::EurocCsvWriter> imu;
  if (!o.imu_path.empty())
    imu = std::make_unique<imud::formats::EurocCsvWriter>(o.imu_path, scenario.imu.with_mag);

  auto write_step = [&] {
    if (truth) {
      imud::formats::TumPose pose;
      pose.timestamp_ns = sim.time_ns();
      pose.position_m = sim.state().x_world_m;
      pose.q_world_body = sim.state().q_world_body;
      truth->write(pose);
    }
    while (auto sample = sim.next_imu_sample())
      if (imu) imu->write(*sample);
  };
  write_step();
  while (!sim.finished()) {
    sim.step();
    write_step();
  }
  if (truth) truth->flush();
  if (imu) imu->flush();
  print_pose(sim);
  return 0;
}

}  // namespace

void imud::imuctl::add_sim_command(CLI::App& app) {
  auto options = std::make_shared<SimOptions>();
  CLI::App* cmd = app.add_subcommand("sim", "Run a simulation scenario: true trajectory (TUM) and IMU samples (EuRoC CSV)");
  cmd->add_option("scenario", options->scenario, "Built-in scenario name or scenario .toml file");
  cmd->add_option("--truth", options->truth_path, "Write the true pose at every integrator step as a TUM file");
  cmd->add_option("--imu", options->imu_path, "Write the simulated IMU samples as EuRoC-style CSV (with magnetometer)");
  cmd->add_option("--duration", options->duration_s, "Run this many seconds (required for scenarios that run forever)")
      ->check(imud::imuctl::in_range(imud::sim::kScenarioDurationRange_s));
  cmd->add_option("--seed", options->seed, "Override the IMU noise seed");
  cmd->add_option("--rate", options->rate_hz, "Override the IMU sample rate, Hz")
      ->check(imud::imuctl::in_range(imud::sim::kImuRateRange_Hz));
  cmd->add_flag("--ideal", options->ideal, "Noise-free IMU measurements");
  cmd->add_flag("--list", options->list, "List the built-in scenarios");
  cmd->add_option("--pty", options->pty_protocol,
                  "Act as a serial device: write the IMU in real time to a new pty in this protocol (" +
                      imud::drivers::sim_encoding_names() + ") until stopped; prints the pty's path");
  cmd->add_option("--link", options->link_path, "With --pty: also create this symlink to the pty");
  cmd->callback([options] {
    try {
      exit_code() = run_sim(*options);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "imuctl sim: %s\n", e.what());
      exit_code() = 1;
    }
  });
}
