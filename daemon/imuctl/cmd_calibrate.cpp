// imuctl calibrate mag|accel: fits the sensor calibration from a recording and prints what it found
// and the [device.calibration] block for the configuration file.
#include "calibration_block.hpp"
#include "commands.hpp"
#include "sample_file.hpp"

#include "imud/calib/accel_calibration.hpp"
#include "imud/calib/mag_calibration.hpp"
#include "imud/formats/format_error.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

namespace imud::imuctl {
// Named, not anonymous: imuctl is one unity translation unit, and the other commands have a logger() too.
namespace calibrate_command {

std::shared_ptr<spdlog::logger> logger() {
  auto l = spdlog::get("imuctl");
  return l ? l : spdlog::default_logger();
}

struct MagOptions {
  std::string input;
  std::optional<double> field_uT;
  double min_coverage = 0.5;
};

int run_mag(const MagOptions& o) {
  std::vector<Eigen::Vector3d> readings;
  for (const auto& s : read_sample_file(o.input))
    if (s.mag_uT && s.mag_uT->allFinite()) readings.push_back(*s.mag_uT);
  if (readings.empty()) {
    logger()->error("{}: no magnetometer readings", o.input);
    return 1;
  }
  calib::MagFitOptions options;
  options.field_uT = o.field_uT;
  options.min_coverage = o.min_coverage;
  const auto r = calib::fit_mag_calibration(readings, options);
  if (!r.calibration) {
    logger()->error("{}: {}", o.input, r.error);
    return 1;
  }
  const calib::MagCalibration& c = *r.calibration;
  std::printf("# imuctl calibrate mag %s\n", o.input.c_str());
  std::printf("# model m_cal = S (m_raw - h); ellipsoid fit of Li and Griffiths (2004), refined in the norm\n");
  std::printf("# readings %zu used, %zu dropped as outliers\n", c.readings_used, c.readings_dropped);
  std::printf("# hard iron h %s uT (|h| %.3f uT)\n", toml_vector(c.hard_iron_uT).c_str(), c.hard_iron_uT.norm());
  std::printf("# soft iron S %s\n", toml_matrix(c.soft_iron).c_str());
  std::printf("# field norm %.3f uT%s, residual %.3f uT RMS\n", c.field_uT, o.field_uT ? " (given)" : " (fitted, det S = 1)",
              c.residual_rms_uT);
  std::printf("# coverage %d of %d directions (%.0f %%)%s%s\n", c.coverage.cells_covered, calib::SphereCoverage::kCells,
              100.0 * c.coverage.fraction(), c.coverage.missing.empty() ? "" : "; missing: ",
              calib::join_directions(c.coverage.missing).c_str());
  std::printf("[device.calibration]\n");
  std::printf("mag_hard_iron_uT = %s\n", toml_vector(c.hard_iron_uT).c_str());
  std::printf("mag_soft_iron = %s\n", toml_matrix(c.soft_iron).c_str());
  return 0;
}

struct AccelOptions {
  std::string input;
  double gravity_m_s2 = fusion::kStandardGravity_m_s2;
  double min_pose_s = 1.0;
};

int run_accel(const AccelOptions& o) {
  calib::AccelFitOptions options;
  options.gravity_m_s2 = o.gravity_m_s2;
  options.min_pose_s = o.min_pose_s;
  const auto r = calib::fit_accel_calibration(read_sample_file(o.input), options);
  if (!r.calibration) {
    logger()->error("{}: {}", o.input, r.error);
    return 1;
  }
  const calib::AccelCalibration& c = *r.calibration;
  const double mg = o.gravity_m_s2 / 1000.0;
  std::printf("# imuctl calibrate accel %s\n", o.input.c_str());
  std::printf("# model a_cal = M (a_raw - b), fitted to |a_cal| = %.5f m/s^2 at %zu still poses (%s)\n", o.gravity_m_s2,
              c.poses.size(), c.misalignment_fitted ? "M symmetric: scale and misalignment" : "M diagonal: scale only, fewer than 9 poses");
  for (const auto& p : c.poses)
    std::printf("#   pose %s m/s^2, %.1f s\n", toml_vector(p.mean_accel_m_s2).c_str(), p.duration_s);
  std::printf("# offset b %s m/s^2 (%.2f mg)\n", toml_vector(c.offset_m_s2).c_str(), c.offset_m_s2.norm() / mg);
  std::printf("# matrix M %s\n", toml_matrix(c.matrix).c_str());
  std::printf("# residual %.3f mg RMS\n", c.residual_rms_m_s2 / mg);
  std::printf("[device.calibration]\n");
  std::printf("accel_offset_m_s2 = %s\n", toml_vector(c.offset_m_s2).c_str());
  std::printf("accel_matrix = %s\n", toml_matrix(c.matrix).c_str());
  return 0;
}

template <typename Run, typename Options>
void set_callback(CLI::App* cmd, Run run, std::shared_ptr<Options> opts) {
  cmd->callback([run, opts] {
    try {
      exit_code() = run(*opts);
    } catch (const formats::FormatError& e) {
      logger()->error("{}", e.what());
      exit_code() = 1;
    }
  });
}

}  // namespace calibrate_command

void add_calibrate_command(CLI::App& app) {
  using namespace calibrate_command;
  CLI::App* cmd = app.add_subcommand(
      "calibrate", "Fit a sensor calibration from a recording and print the [device.calibration] block for imud.toml");
  cmd->require_subcommand(1);

  auto mag = std::make_shared<MagOptions>();
  CLI::App* m = cmd->add_subcommand(
      "mag", "Magnetometer hard and soft iron from a recording turned through many directions (ellipsoid fit)");
  m->add_option("input", mag->input, "IMU CSV file with magnetometer columns, MAVLink .tlog or imud raw capture")
      ->required();
  m->add_option("--field", mag->field_uT,
                "the local field's magnitude [uT] (e.g. from a world magnetic model); default: keep the readings' "
                "own scale (det S = 1)")
      ->check(CLI::Range(1.0, 1000.0));
  m->add_option("--min-coverage", mag->min_coverage,
                "share of the 26 direction cells the readings must cover (0 to 1); less is an error naming the "
                "missing directions")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  set_callback(m, run_mag, mag);

  auto accel = std::make_shared<AccelOptions>();
  CLI::App* a = cmd->add_subcommand(
      "accel", "Accelerometer offsets, scale factors and misalignment from a recording of at least six still poses");
  a->add_option("input", accel->input, "IMU CSV file, MAVLink .tlog or imud raw capture")->required();
  a->add_option("--gravity", accel->gravity_m_s2, "the local gravity [m/s^2]")
      ->check(CLI::Range(9.7, 9.9))
      ->capture_default_str();
  a->add_option("--min-pose", accel->min_pose_s, "shortest rest period taken as a pose [s]")
      ->check(CLI::Range(0.1, 60.0))
      ->capture_default_str();
  set_callback(a, run_accel, accel);
}

}  // namespace imud::imuctl
