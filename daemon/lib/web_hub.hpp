#pragma once
// The web server's shared state, on its own event-loop thread: the devices, the latest report of
// each (for POLL), the connected browsers, and the per-device sample rates the page shows.

#include "gpsd_protocol.hpp"
#include "report.hpp"

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <vector>

namespace imud::daemon {

class WebSession;

class WebHub {
 public:
  WebHub(std::vector<DeviceInfo> devices, std::size_t queue_limit, std::size_t max_sessions = 32);

  /// One batch of a device's reports, to every watching browser (one WebSocket message each).
  void publish(std::size_t device, const ReportBatch& batch);
  void set_device(std::size_t device, DeviceInfo info);
  /// Once a second: each browser gets an IMUD_STATS object with the devices' sample rates.
  void tick(std::chrono::steady_clock::time_point now);

  void add(const std::shared_ptr<WebSession>& session);
  void remove(const std::shared_ptr<WebSession>& session);
  void close_all();

  const std::vector<DeviceInfo>& devices() const { return devices_; }
  const std::vector<std::optional<Report>>& latest_reports() const { return latest_; }
  std::size_t queue_limit() const { return queue_limit_; }
  std::size_t sessions() const { return sessions_.size(); }
  std::size_t max_sessions() const { return max_sessions_; }

 private:
  std::vector<DeviceInfo> devices_;
  std::vector<std::optional<Report>> latest_;
  std::set<std::shared_ptr<WebSession>> sessions_;
  std::vector<std::uint64_t> samples_since_tick_;
  std::chrono::steady_clock::time_point last_tick_ = std::chrono::steady_clock::now();
  std::size_t queue_limit_;
  std::size_t max_sessions_;
};

}  // namespace imud::daemon
