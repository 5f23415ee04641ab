#pragma once
// A BROAD trial in memory (samples, truth, movement ranges) and its score, for the calibration
// tests that distort the trials' magnetometer and run the tracker on them.
#include "broad_data.hpp"  // tests/support
#include "imud/formats/euroc_csv.hpp"
#include "imud/fusion/metrics.hpp"
#include "imud/fusion/tracker.hpp"

#include <functional>
#include <string>
#include <vector>

namespace imud::calib::test {

using imud::test::kBroadTrials;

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
  formats::EurocCsvReader reader(imud::test::broad_file(name, ".imu.csv"));
  fusion::ImuSample s;
  while (reader.next(s)) t.samples.push_back(s);
  t.truth = imud::test::read_broad_truth(name);
  t.ranges = imud::test::read_broad_movement(name);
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
