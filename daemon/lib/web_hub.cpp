#include "web_hub.hpp"

#include "web_session.hpp"

#include <nlohmann/json.hpp>

namespace imud::daemon {

WebHub::WebHub(std::vector<DeviceInfo> devices, std::size_t queue_limit, std::size_t max_sessions)
    : devices_(std::move(devices)),
      latest_(devices_.size()),
      samples_since_tick_(devices_.size(), 0),
      queue_limit_(queue_limit),
      max_sessions_(max_sessions) {}

void WebHub::publish(std::size_t device, const ReportBatch& batch) {
  if (device >= devices_.size() || batch.empty()) return;
  samples_since_tick_[device] += batch.size();
  for (auto it = batch.rbegin(); it != batch.rend(); ++it) {
    if (it->estimate) {
      latest_[device] = *it;
      break;
    }
  }
  // A session may remove itself while writing fails; iterate over a copy.
  const std::vector<std::shared_ptr<WebSession>> sessions(sessions_.begin(), sessions_.end());
  for (const auto& s : sessions) {
    for (const Report& report : batch) s->offer(device, devices_[device].path, report);
    s->flush();
  }
}

void WebHub::set_device(std::size_t device, DeviceInfo info) {
  if (device >= devices_.size()) return;
  devices_[device] = std::move(info);
  if (!devices_[device].activated_unix_ns) latest_[device].reset();
  const std::vector<std::shared_ptr<WebSession>> sessions(sessions_.begin(), sessions_.end());
  for (const auto& s : sessions) s->announce_device(devices_[device]);
}

void WebHub::tick(std::chrono::steady_clock::time_point now) {
  const double elapsed_s = std::chrono::duration<double>(now - last_tick_).count();
  last_tick_ = now;
  if (!(elapsed_s > 0)) return;
  auto rates = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < devices_.size(); ++i) {
    rates.push_back({{"device", devices_[i].path},
                     {"sample_hz", static_cast<double>(samples_since_tick_[i]) / elapsed_s}});
    samples_since_tick_[i] = 0;
  }
  const std::vector<std::shared_ptr<WebSession>> sessions(sessions_.begin(), sessions_.end());
  for (const auto& s : sessions) s->send_stats(rates);
}

void WebHub::add(const std::shared_ptr<WebSession>& session) { sessions_.insert(session); }

void WebHub::remove(const std::shared_ptr<WebSession>& session) { sessions_.erase(session); }

void WebHub::close_all() {
  // close() removes the session from the set: close from a copy.
  const auto sessions = std::move(sessions_);
  sessions_.clear();
  for (const auto& s : sessions) s->close();
}

}  // namespace imud::daemon
