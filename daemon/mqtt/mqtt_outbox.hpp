#pragma once
// What the reader threads hand to the MQTT publisher thread: report batches in a queue bounded in
// reports (when full, the oldest reports are dropped and counted: telemetry wants the latest, and
// a reader thread must never wait for a broker), and the latest presence of each device (never
// dropped: only the newest matters, so it is one slot per device).

#include "gpsd_protocol.hpp"
#include "report.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

namespace imud::daemon {

class MqttOutbox {
 public:
  MqttOutbox(std::size_t device_count, std::size_t report_limit);

  /// Reader threads: a lock, a push, a notify; drops the oldest reports when over the limit.
  void push_reports(std::size_t device, std::shared_ptr<const ReportBatch> batch);
  void set_device(std::size_t device, const DeviceInfo& info);

  struct Batch {
    std::size_t device = 0;
    std::shared_ptr<const ReportBatch> reports;
    std::size_t first = 0;  // reports before this one were dropped
  };
  struct Work {
    std::vector<std::pair<std::size_t, DeviceInfo>> devices;  // presence changes, in no particular order
    std::vector<Batch> batches;                               // in arrival order
    bool empty() const { return devices.empty() && batches.empty(); }
  };
  /// Publisher thread: everything queued, waiting up to `timeout` for something (or wake()).
  Work take(std::chrono::milliseconds timeout);
  /// Ends a take() that is waiting (stop, a reconnect to announce).
  void wake();

  std::uint64_t dropped_reports() const;
  std::size_t queued_reports() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Batch> batches_;
  std::vector<std::optional<DeviceInfo>> devices_;
  std::size_t queued_ = 0;
  std::size_t limit_;
  std::uint64_t dropped_ = 0;
  bool woken_ = false;
};

}  // namespace imud::daemon
