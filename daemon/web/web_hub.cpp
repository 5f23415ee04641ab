#include "web_hub.hpp"

#include "http_session.hpp"
#include "log_text.hpp"
#include "named_logs.hpp"
#include "web_session.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

namespace imud::daemon {

WebHub::WebHub(std::vector<DeviceInfo> devices, std::size_t queue_limit, std::size_t max_sessions,
               ProtocolLimits limits)
    : registry_(std::move(devices)),
      limits_(limits),
      samples_since_tick_(registry_.size(), 0),
      queue_limit_(queue_limit),
      max_sessions_(max_sessions) {}

void WebHub::publish(std::size_t device, const ReportBatch& batch) {
  if (batch.empty() || !registry_.record(device, batch)) return;
  samples_since_tick_[device] += batch.size();
  stats_.reports_in += batch.size();
  // A session may remove itself while writing fails; iterate over a copy.
  const std::vector<std::shared_ptr<WebSession>> sessions(sessions_.begin(), sessions_.end());
  for (const auto& s : sessions) {
    for (const Report& report : batch) s->offer(device, report);
    s->flush();
  }
}

void WebHub::set_device(std::size_t device, DeviceInfo info) {
  if (!registry_.set_device(device, std::move(info))) return;
  const std::vector<std::shared_ptr<WebSession>> sessions(sessions_.begin(), sessions_.end());
  for (const auto& s : sessions) s->announce_device(registry_.device(device));
}

void WebHub::tick(std::chrono::steady_clock::time_point now) {
  const double elapsed_s = std::chrono::duration<double>(now - last_tick_).count();
  last_tick_ = now;
  if (!(elapsed_s > 0)) return;
  auto rates = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < registry_.size(); ++i) {
    rates.push_back({{"device", registry_.device(i).path},
                     {"sample_hz", static_cast<double>(samples_since_tick_[i]) / elapsed_s}});
    samples_since_tick_[i] = 0;
  }
  const std::vector<std::shared_ptr<WebSession>> sessions(sessions_.begin(), sessions_.end());
  for (const auto& s : sessions) s->send_stats(rates);
}

void WebHub::add(const std::shared_ptr<WebSession>& session) {
  sessions_.insert(session);
  ++stats_.clients_accepted;
  stats_.clients_now = sessions_.size();
}

void WebHub::remove(const std::shared_ptr<WebSession>& session, const std::string& peer, CloseReason reason) {
  if (sessions_.erase(session) == 0) return;
  stats_.clients_now = sessions_.size();
  switch (reason) {
    case CloseReason::slow:
      ++stats_.clients_dropped_slow;
      if (drop_log.allow())
        web_log()->warn("browser {} dropped: not reading its replies ({} dropped so far){}", peer,
                        stats_.clients_dropped_slow, drop_log.not_logged());
      break;
    case CloseReason::bad_requests:
      ++stats_.clients_dropped_bad;
      if (drop_log.allow())
        web_log()->warn("browser {} dropped: {} bad requests in a row ({} dropped so far){}", peer,
                        limits_.max_bad_requests, stats_.clients_dropped_bad, drop_log.not_logged());
      break;
    case CloseReason::idle:
      ++stats_.clients_dropped_idle;
      break;
    case CloseReason::peer:
      ++stats_.clients_disconnected;
      if (connection_log.allow())
        web_log()->info("browser {} disconnected ({} now){}", peer, sessions_.size(), connection_log.not_logged());
      break;
  }
}

void WebHub::refused(const std::string& peer) {
  ++stats_.clients_refused;
  if (drop_log.allow())
    web_log()->warn("{}: live display refused: {} already open ({} refused so far){}", peer, max_sessions_,
                    stats_.clients_refused, drop_log.not_logged());
}

void WebHub::bad_request(const std::string& peer, const std::string& error) {
  ++stats_.requests_bad;
  if (request_log.allow())
    web_log()->warn("browser {}: bad request: {} ({} so far){}", peer, printable(error), stats_.requests_bad,
                    request_log.not_logged());
}

void WebHub::close_all() {
  // close() removes the session from the set: close from a copy.
  const auto sessions = std::move(sessions_);
  sessions_.clear();
  for (const auto& s : sessions) s->close(CloseReason::peer);
  const auto http = std::move(http_sessions_);
  http_sessions_.clear();
  for (const auto& [serial, weak] : http)
    if (const auto s = weak.lock()) s->close();
}

std::uint64_t WebHub::http_opened(const std::shared_ptr<HttpSession>& session) {
  const auto serial = ++next_http_serial_;
  http_sessions_.emplace(serial, session);
  return serial;
}

void WebHub::http_closed(std::uint64_t serial) { http_sessions_.erase(serial); }

bool WebHub::shed_oldest_idle_http() {
  for (const auto& [serial, weak] : http_sessions_) {
    const auto s = weak.lock();
    if (s && s->idle()) {
      s->close();
      return true;
    }
  }
  return false;
}

}  // namespace imud::daemon
