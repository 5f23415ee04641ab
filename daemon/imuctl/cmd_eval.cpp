// imuctl eval: BROAD's error metrics of an estimated trajectory against a reference.
#include "commands.hpp"
#include "option_range.hpp"

#include "imud/formats/format_error.hpp"
#include "imud/formats/time_ranges.hpp"
#include "imud/formats/tum_trajectory.hpp"
#include "imud/fusion/metrics.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace imud::imuctl {
namespace {

struct EvalOptions {
  std::string estimate;
  std::string truth;
  std::string movement;
  double tolerance_ms = 1.0;
};

std::vector<fusion::StampedOrientation> to_stamped(const std::vector<formats::TumPose>& poses) {
  std::vector<fusion::StampedOrientation> out;
  out.reserve(poses.size());
  for (const auto& p : poses) out.push_back({p.timestamp_ns, p.q_world_body});
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.timestamp_ns < b.timestamp_ns;
  });
  return out;
}

/// A TUM file; a last line cut short by a full disk is skipped with a warning.
std::vector<formats::TumPose> read_tum(const std::string& path) {
  std::size_t cut_line = 0;
  auto poses = formats::read_tum_file(path, &cut_line);
  if (cut_line != 0) spdlog::warn("{}:{}: last line cut short (no final newline), skipped", path, cut_line);
  return poses;
}

int run_eval(const EvalOptions& o) {
  const auto estimate = to_stamped(read_tum(o.estimate));
  const auto truth = to_stamped(read_tum(o.truth));
  std::vector<fusion::TimeRange> ranges;
  if (!o.movement.empty()) ranges = formats::read_time_ranges(o.movement);
  const auto tolerance_ns = static_cast<std::int64_t>(std::llround(o.tolerance_ms * 1e6));
  const fusion::TrajectoryErrors r = fusion::compare_trajectories(estimate, truth, ranges, tolerance_ns);

  std::printf("estimate rows %zu, truth rows %zu, movement ranges %zu\n", estimate.size(), truth.size(),
              ranges.size());
  std::printf("matched %zu rows; skipped %zu (no truth row within %.3f ms %zu, truth nan %zu, "
              "estimate nan %zu, outside movement ranges %zu)\n",
              r.matched, r.no_truth_row + r.truth_missing + r.estimate_missing + r.outside_ranges,
              o.tolerance_ms, r.no_truth_row, r.truth_missing, r.estimate_missing, r.outside_ranges);
  if (r.matched == 0) {
    std::printf("no rows to score\n");
    return 1;
  }
  std::printf("total_rmse_deg %.4f\nheading_rmse_deg %.4f\ninclination_rmse_deg %.4f\n",
              r.total_rmse_deg, r.heading_rmse_deg, r.inclination_rmse_deg);
  return 0;
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto opts = std::make_shared<EvalOptions>();
  CLI::App* cmd = app.add_subcommand(
      "eval", "BROAD error metrics (total, heading and inclination RMSE in degrees) of an estimated "
              "TUM trajectory against a reference TUM trajectory, rows matched by timestamp");
  cmd->add_option("estimate", opts->estimate, "estimated trajectory (TUM)")->required();
  cmd->add_option("truth", opts->truth, "reference trajectory (TUM; nan rows are skipped)")->required();
  cmd->add_option("--movement", opts->movement,
                  "CSV of inclusive 'start_ns,end_ns' ranges to score (default: all rows)");
  cmd->add_option("--tolerance-ms", opts->tolerance_ms,
                  "largest time difference for a match [ms]")
      ->check(in_range(formats::closed(0, 1e6)))
      ->capture_default_str();
  cmd->callback([opts] {
    try {
      exit_code() = run_eval(*opts);
    } catch (const formats::FormatError& e) {
      spdlog::error("{}", e.what());
      exit_code() = 1;
    }
  });
}

}  // namespace imud::imuctl
