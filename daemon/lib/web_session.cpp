#include "web_session.hpp"

#include "web_hub.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace imud::daemon {

namespace beast = boost::beast;
namespace websocket = beast::websocket;
using json = nlohmann::ordered_json;

namespace {

// Requests are short (kMaxRequestLength); a browser sending more is not the page.
constexpr std::size_t kMaxIncomingMessage = 4096;
// About 0.1 s of a 60 Hz page's reports for two devices: what the kernel holds is late as well.
constexpr int kSendBufferBytes = 32 * 1024;

std::shared_ptr<spdlog::logger> web_log() {
  static auto l = spdlog::get("web") ? spdlog::get("web") : spdlog::default_logger();
  return l;
}

}  // namespace

WebSession::WebSession(beast::tcp_stream stream, WebHub& hub, std::string peer)
    : ws_(std::move(stream)),
      hub_(hub),
      peer_(std::move(peer)),
      decimator_(hub.devices().size()) {
  boost::system::error_code ec;
  beast::get_lowest_layer(ws_).socket().set_option(boost::asio::socket_base::send_buffer_size(kSendBufferBytes), ec);
}

void WebSession::start(beast::http::request<beast::http::empty_body> upgrade) {
  // The HTTP session's timeout would cut a quiet WebSocket; the WebSocket's own pings take over.
  beast::get_lowest_layer(ws_).expires_never();
  ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
  ws_.read_message_max(kMaxIncomingMessage);
  ws_.async_accept(upgrade, [self = shared_from_this()](beast::error_code ec) {
    if (ec) {
      web_log()->info("{}: WebSocket handshake failed: {}", self->peer_, ec.message());
      return;
    }
    self->open_ = true;
    self->hub_.add(self);
    web_log()->info("browser {} connected ({} now)", self->peer_, self->hub_.sessions());
    self->send(version_object());
    self->read();
  });
}

void WebSession::read() {
  ws_.async_read(read_buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
    if (self->closed_) return;
    if (ec) {
      if (ec != websocket::error::closed) web_log()->debug("{}: {}", self->peer_, ec.message());
      self->close();
      return;
    }
    self->splitter_.feed(beast::buffers_to_string(self->read_buffer_.data()));
    self->read_buffer_.consume(self->read_buffer_.size());
    // A message is a whole request even without the ';' or newline a TCP client would send.
    self->splitter_.feed("\n");
    while (auto request = self->splitter_.next()) self->handle_request(*request);
    self->read();
  });
}

void WebSession::handle_request(const std::string& text) {
  const Request r = parse_request(text);
  switch (r.kind) {
    case Request::Kind::error:
      send(error_object(r.error));
      break;
    case Request::Kind::version:
      send(version_object());
      break;
    case Request::Kind::devices:
      send(devices_object(hub_.devices()));
      break;
    case Request::Kind::watch:
      policy_ = apply_watch(policy_, r.watch);
      decimator_.restart();
      send(devices_object(hub_.devices()));
      send(watch_object(policy_));
      break;
    case Request::Kind::poll:
      send(poll_object(hub_.devices(), hub_.latest_reports(), policy_));
      break;
    case Request::Kind::stats:
      send(error_object("STATS is answered on the client port (TCP), not here"));
      break;
  }
}

bool WebSession::wants_device(const std::string& path) const { return !policy_.device || *policy_.device == path; }

void WebSession::offer(std::size_t device, const std::string& path, const Report& report) {
  if (closed_ || !policy_.streaming() || !wants_device(path)) return;
  if (!report.estimate && !policy_.imu) return;
  if (!decimator_.due(device, report.sample.timestamp_ns, policy_.rate_hz)) return;
  const auto t_in = policy_.timing ? std::optional(report.t_in_ns) : std::nullopt;
  if (policy_.imu) {
    imu_line(line_, path, report.sample, report.unix_ns, t_in);
    pending_ += line_;
  }
  if (report.estimate) {
    att_line(line_, path, *report.estimate, policy_.frame, report.unix_ns, t_in);
    pending_ += line_;
  }
}

void WebSession::flush() {
  if (pending_.empty()) return;
  enqueue(std::move(pending_), true);
  pending_.clear();
}

void WebSession::announce_device(const DeviceInfo& device) {
  if (policy_.streaming() && wants_device(device.path)) send(device_object(device));
}

void WebSession::send_stats(const json& device_rates) {
  if (!policy_.streaming()) return;
  send(json{{"class", "IMUD_STATS"}, {"devices", device_rates}, {"dropped", dropped_}});
}

void WebSession::send(const json& object) { enqueue(to_line(object), false); }

void WebSession::enqueue(std::string message, bool report) {
  if (closed_ || !open_) return;
  if (queue_.size() >= hub_.queue_limit()) {
    // Drop the oldest report waiting (not the one being written) rather than disconnect: the page
    // wants the latest state, and a message it would see late is worth less than the new one.
    const auto begin = queue_.begin() + (writing_ ? 1 : 0);
    const auto oldest = std::find_if(begin, queue_.end(), [](const Outgoing& o) { return o.report; });
    const bool made_room = oldest != queue_.end();
    if (made_room) queue_.erase(oldest);
    if (dropped_++ % 1000 == 0)
      web_log()->warn("browser {} is not keeping up: {} messages dropped so far", peer_, dropped_);
    // Only replies waiting: this report is the one dropped. A reply always goes in (they are few).
    if (!made_room && report) return;
  }
  queue_.push_back(Outgoing{std::move(message), report});
  if (!writing_) write_front();
}

void WebSession::write_front() {
  writing_ = true;
  ws_.text(true);
  ws_.async_write(boost::asio::buffer(queue_.front().text), [self = shared_from_this()](beast::error_code ec, std::size_t) {
    if (self->closed_) return;
    if (ec) {
      self->close();
      return;
    }
    self->queue_.pop_front();
    if (self->queue_.empty())
      self->writing_ = false;
    else
      self->write_front();
  });
}

void WebSession::close() {
  if (closed_) return;
  closed_ = true;
  if (open_) web_log()->info("browser {} disconnected", peer_);
  beast::error_code ec;
  beast::get_lowest_layer(ws_).socket().shutdown(boost::asio::ip::tcp::socket::shutdown_both, ec);
  beast::get_lowest_layer(ws_).socket().close(ec);
  // The queue stays until the session is destroyed: a pending write may still refer to it.
  hub_.remove(shared_from_this());
}

}  // namespace imud::daemon
