#pragma once
// One connected client: reads requests, holds its watch policy, and writes queued lines.

#include "gpsd_protocol.hpp"
#include "protocol_session.hpp"
#include "report.hpp"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>

#include <array>
#include <deque>
#include <memory>
#include <string>
#include <vector>

namespace imud::daemon {

namespace asio = boost::asio;

class Server;

/// The lines one report turns into, formatted once and shared by every client that wants them.
class ReportLines {
 public:
  ReportLines(const std::string& device, const Report& report) : device_(device), report_(report) {}
  std::shared_ptr<const std::string> att(WorldFrame frame, bool timing);
  std::shared_ptr<const std::string> imu(bool timing);

 private:
  const std::string& device_;
  const Report& report_;
  std::array<std::shared_ptr<const std::string>, 4> att_;
  std::array<std::shared_ptr<const std::string>, 2> imu_;
};

class ClientSession : public std::enable_shared_from_this<ClientSession> {
 public:
  ClientSession(Server& server, asio::ip::tcp::socket socket);
  void start();
  /// Offers one report; queues what the policy asks for, honouring the rate limit. Nothing is
  /// written until flush().
  void offer(std::size_t device, const Report& report, ReportLines& lines);
  /// Starts writing what offer() queued, unless a write is already under way (then it goes out
  /// with the next one): at most one write per client in flight.
  void flush();
  /// A device appeared or went away.
  void announce_device(const DeviceInfo& device);
  void close();
  const std::string& peer() const { return peer_; }
  /// Whether the client has sent a request yet.
  bool spoke() const { return protocol_.spoke(); }
  /// Order of connection (smaller: connected earlier).
  std::uint64_t serial() const { return serial_; }
  std::size_t queued() const { return queue_.size(); }

 private:
  void read();
  void handle_request(const std::string& text);
  /// Closes the client if it has not sent a request when the idle time is up.
  void start_idle_timer();
  /// Queues a line; false when the queue was full and the session dropped itself.
  bool enqueue(std::shared_ptr<const std::string> line);
  /// Queues and writes at once (replies, DEVICE announcements).
  void send(const nlohmann::ordered_json& object);
  void write_queued();

  Server& server_;
  asio::ip::tcp::socket socket_;
  std::string peer_;
  asio::steady_timer idle_timer_;
  std::array<char, 512> read_buffer_{};
  ProtocolSession protocol_;
  std::deque<std::shared_ptr<const std::string>> queue_;
  std::vector<asio::const_buffer> write_buffers_;
  std::size_t in_flight_ = 0;
  bool writing_ = false;
  bool closed_ = false;
  std::uint64_t serial_;
};

}  // namespace imud::daemon
