#pragma once
// replay:FILE — IMU samples from a EuRoC-style CSV file, paced by their timestamps.
//   ?speed=1 (default) real time; ?speed=N N times faster; ?speed=max as fast as the reader can go.
//   ?loop=1 starts over at the end (timestamps keep increasing: each pass is shifted by the span of
//   the file plus one median sample period, so the tracker never sees time run backwards).
// A file cut short by a crash replays up to the cut: a last line without its newline is dropped.

#include "imud/drivers/device_uri.hpp"
#include "imud/drivers/source.hpp"

#include <chrono>
#include <memory>
#include <optional>
#include <string>

namespace imud::formats {
class EurocCsvReader;
}

namespace imud::drivers {

struct ReplayOptions {
  std::optional<double> speed = 1.0;  // nullopt: as fast as possible
  bool loop = false;
};

/// Reads `?speed=` and `?loop=`; throws std::invalid_argument naming the URI for bad values or
/// unknown parameters.
ReplayOptions parse_replay_options(const DeviceUri& uri);

class ReplaySource final : public Source {
 public:
  /// Throws formats::FormatError when the file cannot be opened.
  ReplaySource(std::string uri_text, std::string path, ReplayOptions options);
  ~ReplaySource() override;

  ReadStatus read(fusion::ImuSample& sample, std::chrono::milliseconds timeout) override;
  const std::string& uri() const override { return uri_; }
  std::string driver() const override { return "replay"; }
  Pacing pacing() const override { return options_.speed ? Pacing::paced : Pacing::unpaced; }

  /// Lines skipped as malformed so far (all passes).
  std::size_t skipped_lines() const { return skipped_total_; }

 private:
  void open_file();

  std::string uri_;
  std::string path_;
  ReplayOptions options_;
  std::unique_ptr<formats::EurocCsvReader> reader_;
  std::size_t skipped_total_ = 0;

  // Pacing: sample time t is due at wall_start_ + (t − first_t_) / speed.
  bool started_ = false;
  std::int64_t first_t_ns_ = 0;
  std::chrono::steady_clock::time_point wall_start_;
  std::optional<fusion::ImuSample> pending_;  // read but not yet due

  // Looping.
  std::int64_t pass_offset_ns_ = 0;
  std::int64_t pass_first_t_ns_ = 0;
  std::int64_t pass_last_t_ns_ = 0;
  std::int64_t last_dt_ns_ = 0;
  bool pass_has_samples_ = false;
  bool finished_ = false;
};

}  // namespace imud::drivers
