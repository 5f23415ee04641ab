#pragma once
// replay:FILE?offline=1: the whole recording is read first (at full speed, through the same
// decoder), smoothed (fusion/offline_smoother.hpp), and the replay then plays at its pace with each
// accepted sample's smoothed estimate in place of the online tracker's.

#include "imud/fusion/estimate.hpp"
#include "imud/fusion/tracker.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace imud::daemon {

class OfflineReplay {
 public:
  /// Non-null when `uri_text` is a replay: URI with offline=1: reads and smooths the file with the
  /// device's tracker settings. Throws what opening or reading the file throws.
  static std::optional<OfflineReplay> open(const std::string& uri_text, const fusion::TrackerConfig& config);

  /// The smoothed estimate for the next sample the replay delivers (samples come in file order;
  /// a looping replay starts over at the file's end), or nullopt when the tracker drops that
  /// sample. `online` is the tracker's estimate for it: its time (the device's time line) is kept.
  std::optional<fusion::Estimate> next(const std::optional<fusion::Estimate>& online);

  std::size_t samples() const { return estimate_at_.size(); }

 private:
  std::vector<fusion::Estimate> estimates_;
  std::vector<std::int32_t> estimate_at_;  // per sample of the file: index into estimates_, or -1
  std::size_t position_ = 0;
};

}  // namespace imud::daemon
