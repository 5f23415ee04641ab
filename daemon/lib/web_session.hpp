#pragma once
// One browser on the WebSocket at /ws: it sends the client protocol's requests (?WATCH={...};,
// ?DEVICES;, ?POLL;) as text messages and receives the same JSON objects as a TCP client, one
// message per device batch (lines separated by CR LF), decimated to the rate it asked for.
// Outgoing messages wait in a bounded queue; when it is full, the oldest report message waiting is
// dropped and counted (the page shows the count): a slow browser loses some of its own frames but
// still sees the latest state, and nobody else notices. The socket's send buffer is kept small for
// the same reason: what waits in the kernel is late too.

#include "gpsd_protocol.hpp"
#include "report.hpp"
#include "report_decimator.hpp"

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

namespace imud::daemon {

class WebHub;

class WebSession : public std::enable_shared_from_this<WebSession> {
 public:
  WebSession(boost::beast::tcp_stream stream, WebHub& hub, std::string peer);
  /// Completes the WebSocket handshake the HTTP request asked for, then starts reading requests.
  void start(boost::beast::http::request<boost::beast::http::empty_body> upgrade);

  /// Adds the report's lines to the next message if the policy wants them now.
  void offer(std::size_t device, const std::string& path, const Report& report);
  /// Sends what offer() collected as one message.
  void flush();
  void announce_device(const DeviceInfo& device);
  void send_stats(const nlohmann::ordered_json& device_rates);
  void close();

 private:
  void read();
  void handle_request(const std::string& text);
  void send(const nlohmann::ordered_json& object);
  /// `report`: a batch of ATT/IMU lines, which may be dropped when the browser falls behind
  /// (replies and DEVICE announcements never are).
  void enqueue(std::string message, bool report);
  void write_front();
  bool wants_device(const std::string& path) const;

  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  WebHub& hub_;
  std::string peer_;
  boost::beast::flat_buffer read_buffer_;
  RequestSplitter splitter_;
  WatchPolicy policy_;
  ReportDecimator decimator_;
  std::string pending_;  // lines collected by offer() for the next message
  std::string line_;     // reused by the line formatters
  struct Outgoing {
    std::string text;
    bool report;
  };
  std::deque<Outgoing> queue_;  // the front is being written while writing_
  std::uint64_t dropped_ = 0;
  bool open_ = false;
  bool writing_ = false;
  bool closed_ = false;
};

}  // namespace imud::daemon
