#pragma once
// One device's reader thread: source → tracker → report sink. The sink must not block for long (the
// daemon's sink records the sample and posts the report to the event loop).

#include "gpsd_protocol.hpp"
#include "report.hpp"

#include "imud/drivers/source.hpp"
#include "imud/fusion/tracker.hpp"

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>

namespace imud::daemon {

struct RunnerSinks {
  /// The device appeared (activated set) or went away (activated empty). Reader thread.
  std::function<void(const DeviceInfo&)> on_device;
  /// Every sample read, with the tracker's estimate when it accepted it. Reader thread.
  std::function<void(std::shared_ptr<const Report>)> on_report;
  /// Only for sources that are not real time: returns when the publisher has room for more
  /// (it may give up waiting, and then a client that stopped reading gets dropped). Empty: never wait.
  std::function<void(const std::atomic<bool>& stop)> wait_for_room;
};

/// Wall-clock time of a sample: device timestamps that already look like Unix time (after
/// 2001-09-09) are used as they are; others (a simulator or a device counting from power-on) are
/// placed at the wall-clock time of the first sample plus the elapsed sample time.
class SampleClock {
 public:
  std::int64_t unix_ns(std::int64_t timestamp_ns);

 private:
  bool started_ = false;
  std::int64_t offset_ns_ = 0;
};

class DeviceRunner {
 public:
  DeviceRunner(std::string path, std::unique_ptr<drivers::Source> source, const fusion::TrackerConfig& tracker,
               RunnerSinks sinks);
  ~DeviceRunner();
  DeviceRunner(const DeviceRunner&) = delete;
  DeviceRunner& operator=(const DeviceRunner&) = delete;

  void start();
  /// Asks the thread to stop after the current read (at most ~100 ms) and joins it.
  void stop();
  bool finished() const { return finished_.load(); }
  const std::string& path() const { return path_; }

 private:
  void run();

  std::string path_;
  std::unique_ptr<drivers::Source> source_;
  fusion::Tracker tracker_;
  RunnerSinks sinks_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> finished_{false};
  std::thread thread_;
};

}  // namespace imud::daemon
