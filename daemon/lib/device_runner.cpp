#include "device_runner.hpp"

#include <spdlog/spdlog.h>

#include <chrono>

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
                           const fusion::TrackerConfig& tracker, RunnerSinks sinks)
    : path_(std::move(path)), source_(std::move(source)), tracker_(tracker), sinks_(std::move(sinks)) {}

DeviceRunner::~DeviceRunner() { stop(); }

void DeviceRunner::start() { thread_ = std::thread([this] { run(); }); }

void DeviceRunner::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void DeviceRunner::run() {
  DeviceInfo info{path_, source_->driver(), now_ns(std::chrono::system_clock::now())};
  sinks_.on_device(info);
  device_log()->info("{}: started ({}, driver {})", path_, source_->uri(), source_->driver());
  SampleClock clock;
  std::uint64_t dropped_logged = 0;
  auto last_drop_log = std::chrono::steady_clock::time_point{};
  try {
    while (!stop_) {
      if (sinks_.wait_for_room) sinks_.wait_for_room(stop_);
      fusion::ImuSample sample;
      const auto status = source_->read(sample, kReadTimeout);
      if (status == drivers::ReadStatus::timeout) continue;
      if (status == drivers::ReadStatus::end) {
        device_log()->info("{}: end of data", path_);
        break;
      }
      auto report = std::make_shared<Report>();
      report->t_in_ns = now_ns(std::chrono::steady_clock::now());
      report->estimate = tracker_.update(sample);
      report->unix_ns = clock.unix_ns(sample.timestamp_ns);
      report->sample = sample;
      const auto& counters = tracker_.counters();
      if (counters.dropped() > dropped_logged) {
        const auto now = std::chrono::steady_clock::now();
        if (now - last_drop_log >= std::chrono::seconds(1)) {  // rate-limited: at most once a second
          device_log()->warn("{}: {} samples dropped so far (non-finite gyro {}, repeated time {}, time backwards {})",
                             path_, counters.dropped(), counters.dropped_nonfinite_gyro,
                             counters.dropped_duplicate_time, counters.dropped_backward_time);
          last_drop_log = now;
          dropped_logged = counters.dropped();
        }
      }
      sinks_.on_report(std::move(report));
    }
  } catch (const std::exception& e) {
    device_log()->error("{}: stopped: {}", path_, e.what());
  }
  const auto& c = tracker_.counters();
  device_log()->info("{}: {} samples in, {} estimates, {} dropped", path_, c.samples_in, c.samples_accepted,
                     c.dropped());
  info.activated_unix_ns.reset();
  sinks_.on_device(info);
  finished_ = true;
}

}  // namespace imud::daemon
