#pragma once
// The committed BROAD trials (tests/data/broad/broad.tar.xz, unpacked by the build into
// IMUD_BROAD_DIR, cmake/broad_data.cmake): file names, the optical reference and the movement
// ranges, read the one way the accuracy, offline and calibration tests all score them.
#include "imud/formats/time_ranges.hpp"
#include "imud/formats/tum_trajectory.hpp"
#include "imud/fusion/metrics.hpp"

#include <string>
#include <vector>

namespace imud::test {

inline const std::string kBroadDir = std::string(IMUD_BROAD_DIR) + "/";

/// The nine trials, in BROAD's numbering.
inline const char* const kBroadTrials[] = {
    "02_undisturbed_slow_rotation_B",  "07_undisturbed_fast_rotation_B", "09_undisturbed_fast_rotation_with_breaks_B",
    "11_undisturbed_slow_translation_B", "16_undisturbed_fast_translation_B", "25_disturbed_tapping_B",
    "27_disturbed_phone_vibration_B",  "30_disturbed_stationary_magnet_C", "33_disturbed_attached_magnet_2cm",
};

/// `name` + suffix (".imu.csv", ".truth.tum", ".movement.csv") in the unpacked folder.
inline std::string broad_file(const std::string& name, const char* suffix) { return kBroadDir + name + suffix; }

/// The optical reference, q_world_body per stamp. Throws formats::FormatError when missing.
inline std::vector<fusion::StampedOrientation> read_broad_truth(const std::string& name) {
  std::vector<fusion::StampedOrientation> truth;
  for (const auto& pose : formats::read_tum_file(broad_file(name, ".truth.tum")))
    truth.push_back({pose.timestamp_ns, pose.q_world_body});
  return truth;
}

/// The ranges BROAD scores. Throws formats::FormatError when missing or malformed.
inline std::vector<fusion::TimeRange> read_broad_movement(const std::string& name) {
  return formats::read_time_ranges(broad_file(name, ".movement.csv"));
}

}  // namespace imud::test
