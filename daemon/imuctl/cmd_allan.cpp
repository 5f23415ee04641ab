// imuctl allan: the overlapping Allan deviation of each gyro and accelerometer axis of a still
// recording, the noise terms read off the curves, plots, and the [imu.gyro] / [imu.accel] keys that
// make the simulator's sensor model (sim/imu_model.hpp) mimic the device.
#include "allan_plot.hpp"
#include "commands.hpp"
#include "sample_file.hpp"

#include "imud/calib/allan_deviation.hpp"
#include "imud/formats/format_error.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>

namespace imud::imuctl {
// Named, not anonymous: imuctl is one unity translation unit.
namespace allan_command {

struct AllanOptions {
  std::string input;
  std::string plot_prefix;
  int points_per_decade = 10;
};

std::shared_ptr<spdlog::logger> allan_logger() {
  auto l = spdlog::get("imuctl");
  return l ? l : spdlog::default_logger();
}

bool write_file(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  return std::fclose(f) == 0 && ok;
}

int run(const AllanOptions& o) {
  const auto samples = read_sample_file(o.input);
  if (samples.size() < 1000) {
    allan_logger()->error("{}: {} samples; the Allan deviation needs a long still recording (an hour or more for the "
                 "rate random walk)", o.input, samples.size());
    return 1;
  }
  // The sample interval: the median step (the recording's own clock; a dropped sample or two does
  // not move it).
  std::vector<std::int64_t> steps;
  for (std::size_t k = 1; k < samples.size(); ++k) steps.push_back(samples[k].timestamp_ns - samples[k - 1].timestamp_ns);
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
  const double dt_s = 1e-9 * static_cast<double>(steps[steps.size() / 2]);
  if (!(dt_s > 0)) {
    allan_logger()->error("{}: timestamps do not increase", o.input);
    return 1;
  }
  const bool have_accel = std::all_of(samples.begin(), samples.end(), [](const auto& s) { return s.accel_m_s2.has_value(); });
  std::printf("# imuctl allan %s: %zu samples, interval %.6g s, %.1f s\n", o.input.c_str(), samples.size(), dt_s,
              dt_s * static_cast<double>(samples.size()));
  std::printf("# overlapping Allan deviation; N white noise, B bias instability, K rate random walk from\n");
  std::printf("# sigma^2(tau) = N^2/tau + (2 ln 2/pi) B^2 + K^2 tau/3\n");
  const char* const axes = "xyz";
  double mean[2][3] = {{0, 0, 0}, {0, 0, 0}};
  for (int sensor = 0; sensor < (have_accel ? 2 : 1); ++sensor) {
    std::vector<AllanCurve> curves;
    for (int axis = 0; axis < 3; ++axis) {
      std::vector<double> series;
      series.reserve(samples.size());
      for (const auto& s : samples) series.push_back(sensor == 0 ? s.gyro_rad_s[axis] : (*s.accel_m_s2)[axis]);
      AllanCurve c{std::string(sensor == 0 ? "gyro " : "accel ") + axes[axis],
                   calib::overlapping_allan_deviation(series, dt_s, o.points_per_decade)};
      const calib::AllanNoise n = calib::fit_allan_noise(c.points);
      std::printf("%-8s N %.4g %s  B %.4g %s  K %.4g %s\n", c.label.c_str(), n.white,
                  sensor == 0 ? "rad/s/sqrt(Hz)" : "m/s^2/sqrt(Hz)", n.bias_instability, sensor == 0 ? "rad/s" : "m/s^2",
                  n.rate_random_walk, sensor == 0 ? "rad/s^2/sqrt(Hz)" : "m/s^3/sqrt(Hz)");
      mean[sensor][0] += n.white / 3;
      mean[sensor][1] += n.bias_instability / 3;
      mean[sensor][2] += n.rate_random_walk / 3;
      curves.push_back(std::move(c));
    }
    if (!o.plot_prefix.empty()) {
      const std::string path = o.plot_prefix + (sensor == 0 ? "-gyro.svg" : "-accel.svg");
      const std::string svg = allan_svg(std::string(sensor == 0 ? "Gyro" : "Accelerometer") + " Allan deviation, " + o.input,
                                        sensor == 0 ? "rad/s" : "m/s^2", curves);
      if (!write_file(path, svg)) {
        allan_logger()->error("{}: cannot write", path);
        return 1;
      }
      std::printf("# plot %s\n", path.c_str());
    }
  }
  std::printf("# for a scenario file (sim/scenarios): the mean of the three axes; the simulator has no key\n");
  std::printf("# for the bias instability\n");
  for (int sensor = 0; sensor < (have_accel ? 2 : 1); ++sensor) {
    std::printf("[imu.%s]\nnoise_density = %.4g\nbias_random_walk = %.4g\n# bias instability %.4g\n",
                sensor == 0 ? "gyro" : "accel", mean[sensor][0], mean[sensor][2], mean[sensor][1]);
  }
  return 0;
}

}  // namespace allan_command

void add_allan_command(CLI::App& app) {
  using namespace allan_command;
  auto opts = std::make_shared<AllanOptions>();
  CLI::App* cmd = app.add_subcommand(
      "allan", "Allan deviation of each gyro and accelerometer axis of a still recording, its noise terms and "
               "the [imu] noise keys for a scenario file");
  cmd->add_option("input", opts->input, "IMU CSV file, MAVLink .tlog or imud raw capture, recorded still")->required();
  cmd->add_option("--plot", opts->plot_prefix, "write PREFIX-gyro.svg and PREFIX-accel.svg");
  cmd->add_option("--points-per-decade", opts->points_per_decade, "cluster sizes per decade of tau")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  cmd->callback([opts] {
    try {
      exit_code() = run(*opts);
    } catch (const formats::FormatError& e) {
      allan_logger()->error("{}", e.what());
      exit_code() = 1;
    }
  });
}

}  // namespace imud::imuctl
