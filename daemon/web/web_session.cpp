#include "web_session.hpp"

#include "named_logs.hpp"
#include "web_hub.hpp"

#include <spdlog/spdlog.h>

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

}  // namespace

WebSession::WebSession(beast::tcp_stream stream, WebHub& hub, std::string peer)
    : ws_(std::move(stream)),
      hub_(hub),
      peer_(std::move(peer)),
      protocol_(hub.registry(), hub.stats(), hub.limits()) {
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
      if (self->hub_.request_log.allow())
        web_log()->info("{}: WebSocket handshake failed: {}{}", self->peer_, ec.message(),
                        self->hub_.request_log.not_logged());
      return;
    }
    self->open_ = true;
    self->hub_.add(self);
    if (self->hub_.connection_log.allow())
      web_log()->info("browser {} connected ({} now){}", self->peer_, self->hub_.sessions(),
                      self->hub_.connection_log.not_logged());
    self->send_reply(version_object());
    self->read();
  });
}

void WebSession::read() {
  ws_.async_read(read_buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
    if (self->closed_) return;
    if (ec) {
      if (ec != websocket::error::closed) web_log()->debug("{}: {}", self->peer_, ec.message());
      self->close(CloseReason::peer);
      return;
    }
    self->protocol_.feed(beast::buffers_to_string(self->read_buffer_.data()));
    self->read_buffer_.consume(self->read_buffer_.size());
    // A message is a whole request even without the ';' or newline a TCP client would send.
    self->protocol_.feed("\n");
    while (auto request = self->protocol_.next_request()) {
      self->handle_request(*request);
      if (self->closed_) return;
    }
    self->read();
  });
}

void WebSession::handle_request(const std::string& text) {
  const ProtocolSession::Outcome out = protocol_.handle(text);
  if (out.error) hub_.bad_request(peer_, *out.error);
  if (out.hang_up) {
    close(CloseReason::bad_requests);
    return;
  }
  for (const auto& reply : out.replies)
    if (!send_reply(reply)) return;
}

void WebSession::offer(std::size_t device, const Report& report) {
  if (closed_ || !protocol_.wants(device, report)) return;
  const WatchPolicy& policy = protocol_.policy();
  const std::string& path = hub_.registry().device(device).path;
  const auto t_in = policy.timing ? std::optional(report.t_in_ns) : std::nullopt;
  if (policy.imu) {
    imu_line(line_, path, report.sample, report.unix_ns, t_in);
    pending_ += line_;
  }
  if (report.estimate) {
    att_line(line_, path, *report.estimate, policy.frame, report.unix_ns, t_in);
    pending_ += line_;
  }
}

void WebSession::flush() {
  if (pending_.empty()) return;
  send_report(std::move(pending_));
  pending_.clear();
}

void WebSession::announce_device(const DeviceInfo& device) {
  if (protocol_.wants_announcement(device)) send_reply(device_object(device));
}

void WebSession::send_stats(const json& device_rates) {
  if (!protocol_.policy().streaming()) return;
  send_report(to_line(json{{"class", "IMUD_STATS"}, {"devices", device_rates}, {"dropped", dropped_}}));
}

bool WebSession::send_reply(const json& object) {
  if (closed_ || !open_) return false;
  if (replies_.size() >= hub_.queue_limit()) {
    close(CloseReason::slow);
    return false;
  }
  replies_.push_back(to_line(object));
  if (!writing_) write_next();
  return true;
}

void WebSession::send_report(std::string message) {
  if (closed_ || !open_) return;
  if (reports_.size() >= hub_.queue_limit()) {
    // Drop the oldest report waiting rather than disconnect: the page wants the latest state, and
    // a message it would see late is worth less than the new one.
    reports_.pop_front();
    ++dropped_;
    if (hub_.drop_log.allow())
      web_log()->warn("browser {} is not keeping up: {} messages dropped so far{}", peer_, dropped_,
                      hub_.drop_log.not_logged());
  }
  reports_.push_back(std::move(message));
  if (!writing_) write_next();
}

void WebSession::write_next() {
  auto& from = replies_.empty() ? reports_ : replies_;
  if (from.empty()) {
    writing_ = false;
    return;
  }
  writing_ = true;
  writing_message_ = std::move(from.front());
  from.pop_front();
  ws_.text(true);
  ws_.async_write(boost::asio::buffer(writing_message_), [self = shared_from_this()](beast::error_code ec, std::size_t) {
    if (self->closed_) return;
    if (ec) {
      self->close(CloseReason::peer);
      return;
    }
    self->write_next();
  });
}

void WebSession::close(CloseReason reason) {
  if (closed_) return;
  closed_ = true;
  beast::error_code ec;
  beast::get_lowest_layer(ws_).socket().shutdown(boost::asio::ip::tcp::socket::shutdown_both, ec);
  beast::get_lowest_layer(ws_).socket().close(ec);
  // writing_message_ stays until the session is destroyed: a pending write may still refer to it.
  if (open_) hub_.remove(shared_from_this(), peer_, reason);
}

}  // namespace imud::daemon
