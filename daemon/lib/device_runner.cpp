#include "device_runner.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <thread>

namespace imud::daemon {

namespace {

constexpr std::int64_t kUnixTimeThresholdNs = 1'000'000'000LL * 1'000'000'000LL;  // 2001-09-09
constexpr auto kReadTimeout = std::chrono::milliseconds(100);

std::int64_t now_ns(auto clock_now) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(clock_now.time_since_epoch()).count();
}

std::shared_ptr<spdlog::logger> device_log() {
  static auto l = spdlog::get("device") ? spdlog::get("device") : spdlog::default_logger();
  return l;
}

}  // namespace

std::int64_t SampleClock::unix_ns(std::int64_t timestamp_ns) {
  if (timestamp_ns >= kUnixTimeThresholdNs) return timestamp_ns;
  if (!started_) {
    started_ = true;
    offset_ns_ = now_ns(std::chrono::system_clock::now()) - timestamp_ns;
  }
  return timestamp_ns + offset_ns_;
}

DeviceRunner::DeviceRunner(std::string path, std::unique_ptr<drivers::Source> source,
                           const fusion::TrackerConfig& tracker, RunnerSinks sinks, SourceFactory reopen,
                           RetryPolicy retry)
    : path_(std::move(path)),
      source_(std::move(source)),
      tracker_config_(tracker),
      sinks_(std::move(sinks)),
      reopen_(std::move(reopen)),
      retry_(retry) {
  fusion::Tracker check(tracker_config_);  // throws now for bad settings, not on the reader thread
}

DeviceRunner::~DeviceRunner() { stop(); }

void DeviceRunner::start() { thread_ = std::thread([this] { run(); }); }

void DeviceRunner::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void DeviceRunner::sleep_unless_stopped(std::chrono::milliseconds d) {
  const auto until = std::chrono::steady_clock::now() + d;
  while (!stop_ && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
        kReadTimeout, until - std::chrono::steady_clock::now()));
}

bool DeviceRunner::open_with_retry(std::chrono::milliseconds& backoff) {
  std::string last_error;
  std::uint64_t failures = 0;
  while (!stop_) {
    try {
      source_ = reopen_();
      if (failures > 0) device_log()->info("{}: opened after {} failed attempts", path_, failures);
      backoff = retry_.initial;
      return true;
    } catch (const std::exception& e) {
      ++failures;
      // One clear error per distinct reason; the retries themselves only at debug level.
      if (e.what() != last_error) {
        device_log()->error("{}: cannot open: {}; retrying (every {} s at most)", path_, e.what(),
                            std::chrono::duration<double>(retry_.max).count());
        last_error = e.what();
      } else {
        device_log()->debug("{}: still cannot open: {}", path_, e.what());
      }
    }
    sleep_unless_stopped(backoff);
    backoff = std::min(backoff * 2, retry_.max);
  }
  return false;
}

void DeviceRunner::run() {
  auto backoff = retry_.initial;
  while (!stop_) {
    if (!source_ && !(reopen_ && open_with_retry(backoff))) break;
    const bool ended = stream();
    if (ended || !reopen_) break;
    // The device went away (a read threw): announced as gone; open it again after a pause.
    source_.reset();
    sleep_unless_stopped(backoff);
  }
  finished_ = true;
}

bool DeviceRunner::stream() {
  // A new tracker and sample clock per session: after a reconnect the device may count from zero.
  fusion::Tracker tracker(tracker_config_);
  DeviceInfo info{path_, source_->driver(), now_ns(std::chrono::system_clock::now())};
  sinks_.on_device(info);
  device_log()->info("{}: started ({}, driver {})", path_, source_->uri(), source_->driver());
  SampleClock clock;
  std::uint64_t dropped_logged = 0;
  auto last_drop_log = std::chrono::steady_clock::time_point{};
  bool ended = false;
  std::shared_ptr<ReportBatch> batch;
  try {
    while (!stop_) {
      if (sinks_.wait_for_room) sinks_.wait_for_room(stop_);
      // Block for the first sample, then take whatever else is ready without waiting: a burst of
      // the simulator or a packet of a USB IMU becomes one batch.
      fusion::ImuSample sample;
      auto status = source_->read(sample, kReadTimeout);
      if (status == drivers::ReadStatus::sample) {
        batch = std::make_shared<ReportBatch>();
        batch->reserve(8);
        while (status == drivers::ReadStatus::sample) {
          Report& report = batch->emplace_back();
          report.t_in_ns = now_ns(std::chrono::steady_clock::now());
          report.estimate = tracker.update(sample);
          report.unix_ns = clock.unix_ns(sample.timestamp_ns);
          report.sample = sample;
          if (batch->size() >= max_batch_ || stop_) break;
          status = source_->read(sample, std::chrono::milliseconds(0));
        }
        const auto& counters = tracker.counters();
        if (counters.dropped() > dropped_logged) {
          const auto now = std::chrono::steady_clock::now();
          if (now - last_drop_log >= std::chrono::seconds(1)) {  // rate-limited: at most once a second
            device_log()->warn(
                "{}: {} samples dropped so far (non-finite gyro {}, repeated time {}, time backwards {})",
                path_, counters.dropped(), counters.dropped_nonfinite_gyro, counters.dropped_duplicate_time,
                counters.dropped_backward_time);
            last_drop_log = now;
            dropped_logged = counters.dropped();
          }
        }
        sinks_.on_reports(std::move(batch));
      }
      if (status == drivers::ReadStatus::end) {
        device_log()->info("{}: end of data", path_);
        ended = true;
        break;
      }
    }
  } catch (const std::exception& e) {
    device_log()->error("{}: stopped: {}", path_, e.what());
    if (batch && !batch->empty()) sinks_.on_reports(std::move(batch));  // what was read before
  }
  const auto& c = tracker.counters();
  device_log()->info("{}: {} samples in, {} estimates, {} dropped", path_, c.samples_in, c.samples_accepted,
                     c.dropped());
  info.activated_unix_ns.reset();
  sinks_.on_device(info);
  return ended;
}

}  // namespace imud::daemon
