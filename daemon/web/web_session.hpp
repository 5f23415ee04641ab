#pragma once
// One browser on the WebSocket at /ws: it sends the client protocol's requests (?WATCH={...};,
// ?DEVICES;, ?POLL;, ?STATS;) as text messages and receives the same JSON objects as a TCP client
// (ProtocolSession answers both), one message per device batch (lines separated by CR LF),
// decimated to the rate it asked for.
// Outgoing messages wait in two bounded queues. Reports (and the once-a-second IMUD_STATS): when
// full, the oldest is dropped and counted (the page shows the count), so a slow browser loses some
// of its own frames but still sees the latest state, and nobody else notices. Replies and DEVICE
// announcements go first and are never dropped: a browser that lets queue_limit of them pile up is
// not reading what it asks for, and is closed. The socket's send buffer is kept small for the same
// reason: what waits in the kernel is late too.

#include "gpsd_protocol.hpp"
#include "protocol_session.hpp"
#include "report.hpp"

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <deque>
#include <memory>
#include <string>

namespace imud::daemon {

class WebHub;

class WebSession : public std::enable_shared_from_this<WebSession> {
 public:
  WebSession(boost::beast::tcp_stream stream, WebHub& hub, std::string peer);
  /// Completes the WebSocket handshake the HTTP request asked for, then starts reading requests.
  void start(boost::beast::http::request<boost::beast::http::empty_body> upgrade);

  /// Adds the report's lines to the next message if the policy wants them now.
  void offer(std::size_t device, const Report& report);
  /// Sends what offer() collected as one message.
  void flush();
  void announce_device(const DeviceInfo& device);
  void send_stats(const nlohmann::ordered_json& device_rates);
  void close(CloseReason reason);

 private:
  void read();
  void handle_request(const std::string& text);
  /// A reply or announcement: never dropped; false when the browser was closed for not reading.
  bool send_reply(const nlohmann::ordered_json& object);
  /// A batch of ATT/IMU lines or IMUD_STATS: the oldest waiting is dropped when the queue is full.
  void send_report(std::string message);
  void write_next();

  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  WebHub& hub_;
  std::string peer_;
  boost::beast::flat_buffer read_buffer_;
  ProtocolSession protocol_;
  std::string pending_;  // lines collected by offer() for the next message
  std::string line_;     // reused by the line formatters
  std::deque<std::string> replies_;
  std::deque<std::string> reports_;
  std::string writing_message_;  // taken off a queue while its write is under way
  std::uint64_t dropped_ = 0;
  bool open_ = false;
  bool writing_ = false;
  bool closed_ = false;
};

}  // namespace imud::daemon
