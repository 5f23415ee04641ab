#include "client_session.hpp"

#include "log_text.hpp"
#include "server.hpp"

#include <boost/asio/buffer.hpp>
#include <boost/asio/write.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cmath>

namespace imud::daemon {

using json = nlohmann::ordered_json;

namespace {
constexpr std::size_t kMaxBuffersPerWrite = 64;
// Room for a whole ATT line (about 450 characters with every key) in one allocation.
constexpr std::size_t kLineCapacity = 640;

std::uint64_t next_serial() {
  static std::atomic<std::uint64_t> n{0};
  return ++n;
}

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

ClientSession::ClientSession(Server& server, asio::ip::tcp::socket socket)
    : server_(server),
      socket_(std::move(socket)),
      idle_timer_(socket_.get_executor()),
      protocol_(server.registry(), server.stats(),
                ProtocolLimits{server.options().max_request_bytes, server.options().max_bad_requests}),
      serial_(next_serial()) {
  boost::system::error_code ec;
  const auto remote = socket_.remote_endpoint(ec);
  peer_ = ec ? std::string("?") : remote.address().to_string() + ":" + std::to_string(remote.port());
}

void ClientSession::start() {
  send(version_object());
  start_idle_timer();
  read();
}

void ClientSession::start_idle_timer() {
  const auto idle = server_.options().idle_timeout;
  if (idle <= std::chrono::milliseconds::zero()) return;
  idle_timer_.expires_after(idle);
  idle_timer_.async_wait([self = shared_from_this()](boost::system::error_code ec) {
    if (ec || self->closed_ || self->protocol_.spoke()) return;
    self->server_.session_closed(self, CloseReason::idle);
  });
}

void ClientSession::read() {
  socket_.async_read_some(asio::buffer(read_buffer_), [self = shared_from_this()](boost::system::error_code ec, std::size_t n) {
    if (self->closed_) return;
    if (ec) {
      self->server_.session_closed(self, CloseReason::peer);
      return;
    }
    self->protocol_.feed(std::string_view(self->read_buffer_.data(), n));
    while (auto request = self->protocol_.next_request()) {
      self->handle_request(*request);
      if (self->closed_) return;
    }
    self->read();
  });
}

void ClientSession::handle_request(const std::string& text) {
  client_log()->debug("{}: request {}", peer_, printable(text.substr(0, kMaxRequestLength)));
  const ProtocolSession::Outcome out = protocol_.handle(text);
  if (out.error) server_.bad_request(*this, *out.error);
  if (out.hang_up) {
    server_.session_closed(shared_from_this(), CloseReason::bad_requests);
    return;
  }
  for (const auto& reply : out.replies) {
    if (!enqueue(std::make_shared<const std::string>(to_line(reply)))) return;
  }
  flush();
}

void ClientSession::offer(std::size_t device, const Report& report, ReportLines& lines) {
  if (closed_ || !protocol_.wants(device, report)) return;
  const WatchPolicy& policy = protocol_.policy();
  if (policy.imu && !enqueue(lines.imu(policy.timing))) return;
  if (report.estimate) enqueue(lines.att(policy.frame, policy.timing));
}

void ClientSession::flush() {
  if (!closed_ && !writing_ && !queue_.empty()) write_queued();
}

void ClientSession::announce_device(const DeviceInfo& device) {
  if (closed_ || !protocol_.wants_announcement(device)) return;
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
  asio::async_write(socket_, write_buffers_, [self = shared_from_this()](boost::system::error_code ec, std::size_t) {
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
  idle_timer_.cancel();
  boost::system::error_code ec;
  socket_.shutdown(asio::ip::tcp::socket::shutdown_both, ec);
  socket_.close(ec);
  // The queue stays until the session is destroyed: a pending write may still refer to it.
}

}  // namespace imud::daemon
