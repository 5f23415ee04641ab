#pragma once
// A client that watches every device on its own thread and keeps, per device, the device times of
// the ATT reports it received and the DEVICE announcements; it counts any line that carries a NaN,
// a null or a quaternion that is not unit. For end-to-end tests of faults: what did clients see?

#include "imud_process.hpp"

#include <atomic>
#include <map>
#include <mutex>
#include <thread>

namespace imud::e2e {

/// Collects what a watching client receives, per device, on its own thread.
class Watcher {
 public:
  explicit Watcher(std::uint16_t port) : client_(port) {
    client_.send("?WATCH={\"enable\":true,\"json\":true}\n");
    thread_ = std::thread([this] { run(); });
  }
  ~Watcher() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  /// Waits until `pred()` holds (checked under the lock) or `timeout` passes.
  template <class Pred>
  bool wait(Pred pred, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      {
        std::lock_guard lock(mutex);
        if (pred()) return true;
      }
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }
  std::mutex mutex;
  std::map<std::string, std::vector<std::int64_t>> att_t_ns;  // per device, in arrival order
  std::map<std::string, std::vector<json>> devices;           // DEVICE objects per path
  std::map<std::string, long> clock_restarts;                  // ATT flagged "clock_restart", per device
  long bad_lines = 0;                                          // non-finite or non-unit output

 private:
  void run();
  Client client_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// Steps of a device's times that are not exactly `step_ns` (a 1 kHz replay: 1 ms): lost reports.
long gaps_in(const std::vector<std::int64_t>& t_ns, std::int64_t step_ns = 1'000'000);
bool strictly_increasing(const std::vector<std::int64_t>& t_ns);

}  // namespace imud::e2e
