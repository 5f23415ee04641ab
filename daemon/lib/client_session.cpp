#include "client_session.hpp"

#include "server.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

namespace imud::daemon {

using json = nlohmann::ordered_json;

namespace {
constexpr std::size_t kMaxBuffersPerWrite = 64;
// Room for a whole ATT line (about 450 characters with every key) in one allocation.
constexpr std::size_t kLineCapacity = 640;

std::shared_ptr<spdlog::logger> client_log() {
  static auto log = spdlog::get("client") ? spdlog::get("client") : spdlog::default_logger();
  return log;
}
}  // namespace

std::shared_ptr<const std::string> ReportLines::att(WorldFrame frame, bool timing) {
  auto& slot = att_[(frame == WorldFrame::ned ? 2u : 0u) + (timing ? 1u : 0u)];
  if (!slot && report_.estimate) {
    auto line = std::make_shared<std::string>();
    line->reserve(kLineCapacity);
    att_line(*line, device_, *report_.estimate, frame, report_.unix_ns,
             timing ? std::optional(report_.t_in_ns) : std::nullopt);
    slot = std::move(line);
  }
  return slot;
}

std::shared_ptr<const std::string> ReportLines::imu(bool timing) {
  auto& slot = imu_[timing ? 1u : 0u];
  if (!slot) {
    auto line = std::make_shared<std::string>();
    line->reserve(kLineCapacity);
    imu_line(*line, device_, report_.sample, report_.unix_ns, timing ? std::optional(report_.t_in_ns) : std::nullopt);
    slot = std::move(line);
  }
  return slot;
}

ClientSession::ClientSession(Server& server, asio::ip::tcp::socket socket, std::size_t device_count)
    : server_(server),
      socket_(std::move(socket)),
      splitter_(server.options().max_request_bytes),
      decimator_(device_count) {
  std::error_code ec;
  const auto remote = socket_.remote_endpoint(ec);
  peer_ = ec ? std::string("?") : remote.address().to_string() + ":" + std::to_string(remote.port());
}

void ClientSession::start() {
  send(version_object());
  read();
}

void ClientSession::read() {
  socket_.async_read_some(asio::buffer(read_buffer_), [self = shared_from_this()](std::error_code ec, std::size_t n) {
    if (self->closed_) return;
    if (ec) {
      self->server_.session_closed(self, CloseReason::peer);
      return;
    }
    self->splitter_.feed(std::string_view(self->read_buffer_.data(), n));
    while (auto request = self->splitter_.next()) {
      self->handle_request(*request);
      if (self->closed_) return;
    }
    self->read();
  });
}

void ClientSession::handle_request(const std::string& text) {
  const Request r = parse_request(text, server_.options().max_request_bytes);
  client_log()->debug("{}: request {}", peer_, text.substr(0, kMaxRequestLength));
  if (r.kind == Request::Kind::error) {
    server_.bad_request(*this, r.error);
    if (++bad_requests_in_a_row_ >= server_.options().max_bad_requests) {
      // Closed at once: a last ERROR queued now would be cut off by the close, and each bad
      // request before this one had its own.
      server_.session_closed(shared_from_this(), CloseReason::bad_requests);
      return;
    }
  } else {
    bad_requests_in_a_row_ = 0;
  }
  switch (r.kind) {
    case Request::Kind::error:
      send(error_object(r.error));
      break;
    case Request::Kind::stats:
      send(stats_object(server_.stats()));
      break;
    case Request::Kind::version:
      send(version_object());
      break;
    case Request::Kind::devices:
      send(devices_object(server_.devices()));
      break;
    case Request::Kind::watch: {
      const bool was_streaming = policy_.streaming();
      policy_ = apply_watch(policy_, r.watch);
      if (r.watch.rate_hz || (policy_.streaming() && !was_streaming)) decimator_.restart();
      send(devices_object(server_.devices()));
      send(watch_object(policy_));
      // Attitude has no standard NMEA sentence that gpsd's clients read, so imud speaks JSON only;
      // a client that asked for NMEA is told so instead of waiting for a stream that never comes.
      if (r.watch.nmea || (policy_.enable && !policy_.json))
        send(error_object("imud streams JSON only: NMEA output is not supported; send \"json\":true"));
      break;
    }
    case Request::Kind::poll:
      send(poll_object(server_.devices(), server_.latest_reports(), policy_));
      break;
  }
}

bool ClientSession::wants_device(const std::string& path) const { return !policy_.device || *policy_.device == path; }

void ClientSession::offer(std::size_t device, const Report& report, ReportLines& lines) {
  if (closed_ || !policy_.streaming()) return;
  if (!report.estimate && !policy_.imu) return;
  if (policy_.device && (device >= server_.devices().size() || server_.devices()[device].path != *policy_.device))
    return;
  if (!decimator_.due(device, report.sample.timestamp_ns, policy_.rate_hz)) return;
  if (policy_.imu && !enqueue(lines.imu(policy_.timing))) return;
  if (report.estimate) enqueue(lines.att(policy_.frame, policy_.timing));
}

void ClientSession::flush() {
  if (!closed_ && !writing_ && !queue_.empty()) write_queued();
}

void ClientSession::announce_device(const DeviceInfo& device) {
  if (closed_ || !policy_.streaming() || !wants_device(device.path)) return;
  send(device_object(device));
}

void ClientSession::send(const json& object) {
  if (enqueue(std::make_shared<const std::string>(to_line(object)))) flush();
}

bool ClientSession::enqueue(std::shared_ptr<const std::string> line) {
  if (closed_) return false;
  if (!line) return true;
  if (queue_.size() >= server_.options().client_queue_limit) {
    server_.session_closed(shared_from_this(), CloseReason::slow);
    return false;
  }
  queue_.push_back(std::move(line));
  return true;
}

void ClientSession::write_queued() {
  writing_ = true;
  write_buffers_.clear();
  in_flight_ = std::min(queue_.size(), kMaxBuffersPerWrite);
  for (std::size_t i = 0; i < in_flight_; ++i) write_buffers_.push_back(asio::buffer(*queue_[i]));
  asio::async_write(socket_, write_buffers_, [self = shared_from_this()](std::error_code ec, std::size_t) {
    if (self->closed_) return;
    if (ec) {
      self->server_.session_closed(self, CloseReason::peer);
      return;
    }
    self->queue_.erase(self->queue_.begin(), self->queue_.begin() + static_cast<std::ptrdiff_t>(self->in_flight_));
    self->in_flight_ = 0;
    self->server_.update_backlog();
    if (self->queue_.empty())
      self->writing_ = false;
    else
      self->write_queued();
  });
}

void ClientSession::close() {
  if (closed_) return;
  closed_ = true;
  std::error_code ec;
  socket_.shutdown(asio::ip::tcp::socket::shutdown_both, ec);
  socket_.close(ec);
  // The queue stays until the session is destroyed: a pending write may still refer to it.
}

}  // namespace imud::daemon
