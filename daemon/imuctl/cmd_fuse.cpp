// imuctl fuse: runs the tracker (the same code the daemon uses) over an IMU CSV file and writes one
// estimate per accepted sample as a TUM trajectory, with the input's timestamps.
#include "commands.hpp"
#include "calibration_block.hpp"
#include "filter_settings.hpp"
#include "option_range.hpp"

#include "imud/drivers/open_source.hpp"
#include "imud/drivers/raw_capture.hpp"
#include "imud/drivers/tlog.hpp"
#include "imud/formats/euroc_csv.hpp"
#include "imud/formats/format_error.hpp"
#include "imud/formats/number_text.hpp"
#include "imud/formats/tum_trajectory.hpp"
#include "imud/fusion/mounting.hpp"
#include "imud/fusion/offline_smoother.hpp"
#include "imud/fusion/output_reference.hpp"
#include "imud/fusion/tracker.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace imud::imuctl {
namespace {

struct FuseOptions {
  std::string input;
  std::string output;
  std::string filter = "layered";
  std::string init = "auto";
  std::string integrator = std::string(fusion::integrator_name(fusion::TrackerConfig{}.integrator));
  std::string remap = "identity";
  std::string mounting;                   // empty: identity (mounting.hpp's text forms)
  std::optional<double> declination_deg;  // east positive; the estimates' heading is then true
  std::optional<double> gap_threshold_s;  // nullopt: learnt from the stream
  bool skip_bad_lines = false;
  bool ignore_mag = false;
  bool offline = false;
  double latency_s = 0.0;
  fusion::LayeredParams layered;              // --layered.NAME, bound to its settings table
  fusion::ComplementaryParams complementary;  // --complementary.NAME, bound to its settings table
  fusion::OnlineMagConfig online_mag;        // --online-mag, --online-mag.NAME
};

/// "w,x,y,z" → quaternion (normalized); nullopt when malformed or zero.
std::optional<fusion::Quat> parse_wxyz(const std::string& text) {
  std::string_view fields[4];
  if (formats::split_fields(text, ',', fields, 4) != 4) return std::nullopt;
  fusion::QuatWxyz wxyz{};
  for (std::size_t k = 0; k < 4; ++k) {
    const auto v = formats::parse_double(fields[k]);
    if (!v || !std::isfinite(*v)) return std::nullopt;
    wxyz[k] = *v;
  }
  const fusion::Quat q = fusion::quat_from_wxyz(wxyz);
  if (!(q.norm() > 1e-9)) return std::nullopt;
  return q.normalized();
}

std::shared_ptr<spdlog::logger> logger() {
  auto l = spdlog::get("imuctl");
  return l ? l : spdlog::default_logger();
}

/// What the online magnetometer calibration learnt, and the [device.calibration] lines that hold it.
void print_online_mag(const fusion::OnlineMagCalibrator& m) {
  const fusion::OnlineMagState& s = m.state();
  const fusion::OnlineMagCounters& c = m.counters();
  std::printf("online magnetometer calibration: %s; h [%.3f, %.3f, %.3f] uT (largest sigma %.3f uT); "
              "pairs used %llu, gated %llu, disturbed readings %llu, relearnt %llu times\n",
              s.ready ? "ready" : "not ready", s.hard_iron_uT.x(), s.hard_iron_uT.y(), s.hard_iron_uT.z(),
              m.hard_iron_sigma_uT(), static_cast<unsigned long long>(c.pairs_used),
              static_cast<unsigned long long>(c.pairs_gated), static_cast<unsigned long long>(c.entries_disturbed),
              static_cast<unsigned long long>(c.relearns));
  if (!s.ready) return;
  std::printf("[device.calibration]\nmag_hard_iron_uT = %s\nmag_soft_iron = %s\n", toml_vector(s.hard_iron_uT).c_str(),
              toml_matrix(s.soft_iron).c_str());
}

int run_fuse(const FuseOptions& o) {
  fusion::TrackerConfig config;
  config.filter = o.filter;
  const auto integrator = fusion::parse_integrator(o.integrator);
  if (!integrator) {
    logger()->error("unknown integrator '{}' (euler, exponential, coning)", o.integrator);
    return 2;
  }
  config.integrator = *integrator;
  const auto remap = fusion::AxisRemap::parse(o.remap);
  if (!remap) {
    logger()->error("bad axis remap '{}': expected e.g. 'x,-z,y' (a proper rotation)", o.remap);
    return 2;
  }
  config.axis_remap = *remap;
  if (!o.mounting.empty()) {
    const auto m = fusion::parse_mounting(o.mounting);
    if (const auto* error = std::get_if<std::string>(&m)) {
      logger()->error("--mounting: {}", *error);
      return 2;
    }
    config.mounting = std::get<fusion::Quat>(m);
  }
  const fusion::OutputReference reference(o.declination_deg);
  if (o.init != "auto" && o.offline) {
    logger()->error("--init does not apply to --offline (the forward pass starts from the backward pass's estimate)");
    return 2;
  }
  if (o.init != "auto") {
    const auto q = parse_wxyz(o.init);
    if (!q) {
      logger()->error("bad --init '{}': expected 'auto' or 'w,x,y,z'", o.init);
      return 2;
    }
    config.initial_q_world_body = *q;
  }
  config.layered = o.layered;
  config.online_mag = o.online_mag;
  if (o.online_mag.enabled && o.offline) {
    logger()->error("--online-mag does not apply to --offline");
    return 2;
  }
  if (o.gap_threshold_s) {
    if (const auto error = fusion::set_gap_threshold(config, *o.gap_threshold_s)) {
      logger()->error("--gap-threshold {}", *error);
      return 2;
    }
  }
  config.complementary = o.complementary;
  if (const auto error = fusion::set_latency(config, o.latency_s)) {
    logger()->error("--latency {}", *error);
    return 2;
  }

  const auto t0 = std::chrono::steady_clock::now();
  fusion::Tracker tracker(config);
  // A MAVLink telemetry log or an imud raw capture is decoded as `replay:` decodes it; anything
  // else is an IMU CSV file.
  std::unique_ptr<drivers::Source> capture;
  if (drivers::is_tlog(o.input) || drivers::is_raw_capture(o.input))
    capture = drivers::open_source(drivers::parse_device_uri("replay:" + o.input + "?speed=max"));
  std::unique_ptr<formats::EurocCsvReader> csv;
  if (!capture) csv = std::make_unique<formats::EurocCsvReader>(o.input, formats::CsvReadOptions{o.skip_bad_lines});
  auto next = [&](fusion::ImuSample& s) {
    if (csv) return csv->next(s);
    while (true) {
      const auto status = capture->read(s, std::chrono::milliseconds(100));
      if (status == drivers::ReadStatus::sample) return true;
      if (status == drivers::ReadStatus::end) return false;
    }
  };
  // Nine decimals instead of the shortest form: a fuse is mostly text in and out, and the error
  // (<= ~1e-9 rad) is far below any metric's resolution.
  formats::TumWriter writer(o.output, "imuctl fuse " + o.input + " --filter " + o.filter +
                                          "; q = q_world_body, world ENU",
                            formats::TumPrecision::nine_decimals);
  fusion::ImuSample sample;
  std::uint64_t written = 0;
  fusion::TrackerCounters offline_counters;
  if (o.offline) {
    // The whole recording first: the smoother estimates every sample from both sides of it.
    std::vector<fusion::ImuSample> samples;
    while (next(sample)) {
      if (o.ignore_mag) sample.mag_uT.reset();
      samples.push_back(sample);
    }
    fusion::OfflineParams offline;
    offline.tracker = config;
    offline_counters = fusion::smooth_offline(samples, offline, [&](std::size_t, fusion::Estimate e) {
      reference.apply(e);
      writer.write(formats::TumPose{e.timestamp_ns, Eigen::Vector3d::Zero(), e.q_world_body});
      ++written;
    });
  }
  while (!o.offline && next(sample)) {
    if (o.ignore_mag) sample.mag_uT.reset();
    auto estimate = tracker.update(sample);
    if (!estimate) continue;
    reference.apply(*estimate);
    writer.write(formats::TumPose{estimate->timestamp_ns, Eigen::Vector3d::Zero(), estimate->q_world_body});
    ++written;
  }
  if (csv && csv->cut_last_line() != 0)
    logger()->warn("{}:{}: last line cut short (no final newline), skipped", o.input, csv->cut_last_line());
  if (!writer.flush()) throw formats::FormatError(o.output, 0, "write failed");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const fusion::TrackerCounters& c = o.offline ? offline_counters : tracker.counters();
  std::printf("filter %s%s, integrator %s\n", o.filter.c_str(), o.offline ? " (offline)" : "", o.integrator.c_str());
  std::printf("samples read %llu, estimates written %llu, dropped %llu (nonfinite gyro %llu, "
              "implausible gyro %llu, duplicate time %llu, backward time %llu)\n",
              static_cast<unsigned long long>(c.samples_in), static_cast<unsigned long long>(written),
              static_cast<unsigned long long>(c.dropped()),
              static_cast<unsigned long long>(c.dropped_nonfinite_gyro),
              static_cast<unsigned long long>(c.dropped_implausible_gyro),
              static_cast<unsigned long long>(c.dropped_duplicate_time),
              static_cast<unsigned long long>(c.dropped_backward_time));
  std::printf("handled: gaps %llu, long steps %llu, accel nonfinite %llu, mag nonfinite %llu, saturated "
              "gyro/accel/mag %llu/%llu/%llu, held gyro/accel/mag %llu/%llu/%llu, accel rejected %llu, "
              "mag disturbed %llu, rest %llu\n",
              static_cast<unsigned long long>(c.gaps), static_cast<unsigned long long>(c.long_steps),
              static_cast<unsigned long long>(c.accel_nonfinite),
              static_cast<unsigned long long>(c.mag_nonfinite),
              static_cast<unsigned long long>(c.gyro_saturated),
              static_cast<unsigned long long>(c.accel_saturated),
              static_cast<unsigned long long>(c.mag_saturated),
              static_cast<unsigned long long>(c.gyro_held), static_cast<unsigned long long>(c.accel_held),
              static_cast<unsigned long long>(c.mag_held),
              static_cast<unsigned long long>(c.accel_rejected),
              static_cast<unsigned long long>(c.mag_disturbed),
              static_cast<unsigned long long>(c.rest_samples));
  if (csv && csv->skipped_lines() > 0)
    std::printf("skipped %zu malformed lines (first: %s)\n", csv->skipped_lines(),
                csv->first_skip_reason().c_str());
  if (const fusion::OnlineMagCalibrator* m = o.offline ? nullptr : tracker.online_mag()) print_online_mag(*m);
  std::printf("%.3f s, %.0f samples/s\n", seconds,
              seconds > 0 ? static_cast<double>(c.samples_in) / seconds : 0.0);
  return 0;
}

/// --PREFIX.NAME for every setting of the configuration file's [device.SECTION]: the same name,
/// unit, range and description (filter_settings.hpp). `aliases` gives a setting a second, older
/// option name ("accel_gain_per_s" → "--accel-gain").
template <class Params>
void add_filter_options(CLI::App& cmd, const std::string& prefix, const std::string& section,
                        std::span<const daemon::FilterSetting<Params>> table, Params& params,
                        const std::map<std::string_view, std::string>& aliases = {}, std::string title = {}) {
  if (title.empty()) title = "The " + section + " filter";
  const std::string group = title + " (the configuration file's [device." + section + "], same names)";
  for (const auto& s : table) {
    const std::string key = "--" + prefix + "." + std::string(s.name);
    std::string name = key;
    if (const auto alias = aliases.find(s.name); alias != aliases.end()) name += "," + alias->second;
    const std::string unit = s.unit.empty() || s.unit == "1" ? "" : "[" + std::string(s.unit) + "] ";
    const std::string doc = unit + std::string(s.doc) + "; default " + daemon::default_text(s) +
                            (s.flag ? "" : "; " + daemon::range_text(s));
    if (s.flag) {
      cmd.add_option(name, s.flag(params), doc)->group(group);
      continue;
    }
    const daemon::FilterSetting<Params>* setting = &s;
    cmd.add_option_function<double>(
           name, [setting, &params](double v) { daemon::store_number(*setting, params, v); }, doc)
        ->group(group)
        ->check(CLI::Validator(
            [setting](std::string& text) -> std::string {
              const auto v = formats::parse_double(text);
              if (!v) return "expected a number, not '" + text + "'";
              // CLI11 puts the option's name before the message: "--x.y: 0.5 is outside …".
              const auto error = daemon::range_error(*setting, "", *v);
              return error ? error->substr(3) : std::string();
            },
            "", ""));
  }
}

}  // namespace

void add_fuse_command(CLI::App& app) {
  auto opts = std::make_shared<FuseOptions>();
  std::string filters;
  for (const auto& name : fusion::known_filter_names()) filters += (filters.empty() ? "" : ", ") + name;
  CLI::App* cmd = app.add_subcommand(
      "fuse", "Run the orientation tracker over an IMU CSV file (EuRoC / TUM-VI imu0/data.csv, "
              "optional magnetometer columns in uT) and write a TUM trajectory");
  cmd->add_option("input", opts->input, "IMU CSV file, MAVLink .tlog or imud raw capture")->required();
  cmd->add_option("--out,-o", opts->output, "output TUM trajectory file")->required();
  cmd->add_option("--filter", opts->filter, "filter: " + filters)
      ->check(CLI::IsMember(fusion::known_filter_names()))
      ->capture_default_str();
  cmd->add_option("--init", opts->init,
                  "initial orientation: 'auto' (from the first accelerometer and magnetometer "
                  "reading) or 'w,x,y,z'")
      ->capture_default_str();
  cmd->add_option("--integrator", opts->integrator, "euler, exponential or coning")->capture_default_str();
  cmd->add_option("--remap", opts->remap, "body axes from sensor axes, e.g. 'x,-z,y'")->capture_default_str();
  cmd->add_option("--mounting", opts->mounting,
                  "rotation from the remapped sensor axes to the body's, after --remap: 'w,x,y,z' or "
                  "Euler angles in degrees 'SEQ:a1,a2,a3' (e.g. 'ZYX:90,0,0', 'XYZ-extrinsic:0,10,0')");
  cmd->add_option("--declination", opts->declination_deg,
                  "magnetic declination [deg], east positive: the estimates' heading is then from true north")
      ->check(CLI::Range(-fusion::kMaxDeclination_deg, fusion::kMaxDeclination_deg));
  cmd->add_option("--gap-threshold", opts->gap_threshold_s,
                  "longest step integrated [s], at most 3600; default: five of the stream's own sample "
                  "intervals, at least 0.1");
  cmd->add_flag("--skip-bad-lines", opts->skip_bad_lines, "skip and count malformed lines instead of failing");
  cmd->add_flag("--ignore-mag", opts->ignore_mag, "do not use the magnetometer columns (6D)");
  cmd->add_flag("--offline", opts->offline,
                "smooth: read the whole file, then estimate every sample from the samples before and "
                "after it (a backward and a forward pass of the filter, combined)");
  cmd->add_option("--latency", opts->latency_s,
                  "layered: the sensor's readings lag the motion by this much [s]; the published "
                  "orientation is predicted ahead by it with the current rate; 0: off")
      ->capture_default_str();
  add_filter_options(*cmd, "layered", "layered", daemon::layered_settings(), opts->layered);
  // The complementary filter's first five options keep their older names beside the table's.
  add_filter_options(*cmd, "complementary", "complementary", daemon::complementary_settings(), opts->complementary,
                     {{"accel_gain_per_s", "--accel-gain"},
                      {"mag_gain_per_s", "--mag-gain"},
                      {"integral_gain_per_s2", "--integral-gain"},
                      {"accel_rejection_m_s2", "--accel-rejection"},
                      {"accel_lowpass_tau_s", "--accel-lowpass"}});
  cmd->add_flag("--online-mag", opts->online_mag.enabled,
                "learn the magnetometer's hard and soft iron while the device turns (applied once ready)");
  add_filter_options(*cmd, "online-mag", "online_mag", daemon::online_mag_settings(), opts->online_mag, {},
                     "Online magnetometer calibration");
  cmd->callback([opts] {
    try {
      exit_code() = run_fuse(*opts);
    } catch (const formats::FormatError& e) {
      logger()->error("{}", e.what());
      exit_code() = 1;
    }
  });
}

}  // namespace imud::imuctl
