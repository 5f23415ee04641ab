#pragma once
// A BROAD trial in memory (samples, truth, movement ranges) and its score, for the calibration
// tests that distort the trials' magnetometer and run the tracker on them.
#include "imud/formats/euroc_csv.hpp"
#include "imud/formats/line_reader.hpp"
#include "imud/formats/number_text.hpp"
#include "imud/formats/tum_trajectory.hpp"
#include "imud/fusion/metrics.hpp"
#include "imud/fusion/tracker.hpp"

#include <functional>
#include <string>
#include <vector>

namespace imud::calib::test {

// Unpacked from tests/data/broad/broad.tar.xz by the build (cmake/broad_data.cmake).
inline const std::string kBroadDir = std::string(IMUD_BROAD_DIR) + "/";

inline const char* const kBroadTrials[] = {
    "02_undisturbed_slow_rotation_B",  "07_undisturbed_fast_rotation_B", "09_undisturbed_fast_rotation_with_breaks_B",
    "11_undisturbed_slow_translation_B", "16_undisturbed_fast_translation_B", "25_disturbed_tapping_B",
    "27_disturbed_phone_vibration_B",  "30_disturbed_stationary_magnet_C", "33_disturbed_attached_magnet_2cm",
};

struct BroadTrial {
  std::string name;
  std::vector<fusion::ImuSample> samples;
  std::vector<fusion::StampedOrientation> truth;
  std::vector<fusion::TimeRange> ranges;
};

/// Throws (formats::FormatError) when a file is missing: nothing skips.
inline BroadTrial load_broad_trial(const std::string& name) {
  BroadTrial t;
  t.name = name;
  formats::EurocCsvReader reader(kBroadDir + name + ".imu.csv");
  fusion::ImuSample s;
  while (reader.next(s)) t.samples.push_back(s);
  for (const auto& pose : formats::read_tum_file(kBroadDir + name + ".truth.tum"))
    t.truth.push_back({pose.timestamp_ns, pose.q_world_body});
  formats::LineReader lines(kBroadDir + name + ".movement.csv");
  std::string_view line;
  while (lines.next(line)) {
    if (line.empty() || line.front() == '#') continue;
    std::string_view f[2];
    if (formats::split_fields(line, ',', f, 2) != 2) continue;
    t.ranges.push_back({*formats::parse_int64(f[0]), *formats::parse_int64(f[1])});
  }
  return t;
}

/// The 9D total RMSE [deg] over the movement ranges of the tracker run on the samples, each
/// passed through `change` first.
inline double total_rmse_deg(const BroadTrial& t, const fusion::TrackerConfig& config,
                             const std::function<void(fusion::ImuSample&)>& change = {}) {
  fusion::Tracker tracker(config);
  std::vector<fusion::StampedOrientation> estimate;
  estimate.reserve(t.samples.size());
  for (fusion::ImuSample s : t.samples) {
    if (change) change(s);
    if (const auto e = tracker.update(s)) estimate.push_back({e->timestamp_ns, e->q_world_body});
  }
  return fusion::compare_trajectories(estimate, t.truth, t.ranges, 1'000'000).total_rmse_deg;
}

}  // namespace imud::calib::test
