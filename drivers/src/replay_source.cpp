#include "imud/drivers/replay_source.hpp"

#include "imud/formats/euroc_csv.hpp"
#include "imud/formats/format_error.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <stdexcept>
#include <thread>

namespace imud::drivers {

namespace {

/// EuRoC files write nan where a sensor has no reading; inside imud that is "absent".
void absent_if_not_finite(std::optional<Eigen::Vector3d>& v) {
  if (v && !v->allFinite()) v.reset();
}

}  // namespace

ReplayOptions parse_replay_options(const DeviceUri& uri) {
  ReplayOptions options;
  for (const auto& [key, value] : uri.params) {
    if (key == "speed") {
      if (value == "max") {
        options.speed.reset();
        continue;
      }
      options.speed = uri.number("speed", kPlaybackSpeedRange);
    } else if (key == "loop") {
      if (value != "0" && value != "1")
        throw std::invalid_argument("device '" + uri.text + "': loop must be 0 or 1, not '" + value + "'");
      options.loop = value == "1";
    } else if (key == "offline") {
      // Read by the daemon (smoothing needs the whole file first); the source plays as usual.
      if (value != "0" && value != "1")
        throw std::invalid_argument("device '" + uri.text + "': offline must be 0 or 1, not '" + value + "'");
    } else {
      throw std::invalid_argument("device '" + uri.text + "': unknown parameter '" + key +
                                  "' (replay knows speed, loop, offline)");
    }
  }
  return options;
}

ReplaySource::ReplaySource(std::string uri_text, std::string path, ReplayOptions options)
    : uri_(std::move(uri_text)), path_(std::move(path)), options_(options) {
  open_file();
}

ReplaySource::~ReplaySource() = default;

void ReplaySource::open_file() {
  // The reader skips a last line without a final newline (the line a crash cut short).
  reader_ = std::make_unique<formats::EurocCsvReader>(path_, formats::CsvReadOptions{.skip_bad_lines = true});
}

ReadStatus ReplaySource::read(fusion::ImuSample& sample, std::chrono::milliseconds timeout) {
  if (finished_) return ReadStatus::end;
  if (!pending_) {
    fusion::ImuSample next;
    bool have = reader_->next(next);
    if (!have && options_.loop && pass_has_samples_) {
      skipped_total_ += reader_->skipped_lines();
      pass_offset_ns_ += pass_last_t_ns_ - pass_first_t_ns_ + std::max<std::int64_t>(last_dt_ns_, 1);
      pass_has_samples_ = false;
      open_file();
      have = reader_->next(next);
    }
    if (!have) {
      skipped_total_ += reader_->skipped_lines();
      if (skipped_total_ > 0) {
        if (auto log = spdlog::get("device"))
          log->warn("{}: skipped {} malformed lines (first: {})", uri_, skipped_total_,
                    reader_->first_skip_reason());
      }
      finished_ = true;
      return ReadStatus::end;
    }
    if (pass_has_samples_) {
      last_dt_ns_ = next.timestamp_ns - pass_last_t_ns_;
    } else {
      pass_first_t_ns_ = next.timestamp_ns;
      pass_has_samples_ = true;
    }
    pass_last_t_ns_ = next.timestamp_ns;
    next.timestamp_ns += pass_offset_ns_;
    absent_if_not_finite(next.accel_m_s2);
    absent_if_not_finite(next.mag_uT);
    pending_ = next;
  }
  if (options_.speed) {
    const auto now = std::chrono::steady_clock::now();
    if (!started_) {
      started_ = true;
      first_t_ns_ = pending_->timestamp_ns;
      wall_start_ = now;
    }
    const double offset_ns = static_cast<double>(pending_->timestamp_ns - first_t_ns_) / *options_.speed;
    // Beyond a century the sample is as good as never due; the cast below must not overflow.
    if (offset_ns > 3e18) {
      std::this_thread::sleep_for(timeout);
      return ReadStatus::timeout;
    }
    const auto due = wall_start_ + std::chrono::nanoseconds(static_cast<std::int64_t>(offset_ns));
    if (due > now) {
      if (due - now > timeout) {
        std::this_thread::sleep_for(timeout);
        return ReadStatus::timeout;
      }
      std::this_thread::sleep_until(due);
    }
  }
  sample = *pending_;
  pending_.reset();
  return ReadStatus::sample;
}

}  // namespace imud::drivers
