#pragma once
// The client protocol server: TCP acceptors and client sessions on one asio event loop.
// Everything here runs on the event-loop thread; reader threads hand reports over with asio::post.
// The loop never waits on a client: each client has a bounded queue of outgoing lines, and a client
// whose queue is full (it stopped reading and its socket buffer filled) is dropped, counted and
// logged; the others do not notice.

#include "gpsd_protocol.hpp"
#include "listen_address.hpp"
#include "log_budget.hpp"
#include "report.hpp"

#include <asio.hpp>

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace imud::daemon {

struct ServerOptions {
  std::vector<ListenAddress> listen{ListenAddress{}};
  std::size_t client_queue_limit = 1024;     // outgoing lines per client before it is dropped
  int client_send_buffer_bytes = 128 * 1024;  // SO_SNDBUF per client socket; 0 = kernel default
  /// Clients at once; one more is told so (ERROR) and closed. Each costs a socket, its buffers and
  /// a share of the loop, so an unbounded number is a way to starve everyone.
  std::size_t max_clients = 64;
  std::size_t max_request_bytes = kMaxRequestLength;
  /// Bad requests in a row (malformed, unknown, too long) before a client is disconnected: a
  /// client sending garbage is not speaking the protocol, and answering each line costs the loop.
  int max_bad_requests = 16;
};

/// Why a client session ended.
enum class CloseReason { peer, slow, bad_requests };

struct ServerStats {
  std::uint64_t clients_accepted = 0;
  std::uint64_t clients_refused = 0;        // max_clients reached
  std::uint64_t clients_dropped_slow = 0;   // queue full
  std::uint64_t clients_dropped_bad = 0;    // max_bad_requests in a row
  std::uint64_t clients_disconnected = 0;   // closed by the client or a socket error
  std::uint64_t requests_bad = 0;           // answered with ERROR
  std::uint64_t reports_in = 0;
  std::size_t clients_now = 0;
};

/// imud's STATS reply (`?STATS;`, not in gpsd): the counters above, so that what the server
/// refused, dropped and answered with ERROR can be read without the log.
nlohmann::ordered_json stats_object(const ServerStats& stats);

class ClientSession;

class Server {
 public:
  /// Binds every listen address; throws std::runtime_error naming the address on failure.
  Server(asio::io_context& io, ServerOptions options, std::vector<DeviceInfo> devices);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// The bound endpoints (with the real port when 0 was asked for).
  std::vector<asio::ip::tcp::endpoint> local_endpoints() const;

  /// One batch of a device's reports: each client gets all the lines it wants from it in one write.
  void publish(std::size_t device, const ReportBatch& batch);
  /// A device appeared or went away: remembered for DEVICES, announced to watchers as DEVICE.
  void set_device(std::size_t device, DeviceInfo info);
  /// Closes the acceptors and every client.
  void stop();
  const ServerStats& stats() const { return stats_; }

  /// The longest client queue, readable from any thread: a source that is not real time (a replay
  /// at speed=max) waits while it is long, so a client reading at full rate paces the replay
  /// instead of being dropped.
  std::size_t backlog() const { return backlog_.load(std::memory_order_relaxed); }
  void update_backlog();

  // For sessions.
  const std::vector<DeviceInfo>& devices() const { return devices_; }
  /// Per device, its latest report with an estimate (for POLL).
  const std::vector<std::optional<Report>>& latest_reports() const { return latest_; }
  const ServerOptions& options() const { return options_; }
  void session_closed(const std::shared_ptr<ClientSession>& session, CloseReason reason);
  /// A request answered with ERROR: counted, and logged within the budget.
  void bad_request(const ClientSession& session, const std::string& error);

 private:
  void accept(std::size_t acceptor_index);
  void refuse(asio::ip::tcp::socket& socket);

  asio::io_context& io_;
  ServerOptions options_;
  std::vector<std::unique_ptr<asio::ip::tcp::acceptor>> acceptors_;
  std::set<std::shared_ptr<ClientSession>> sessions_;
  std::vector<DeviceInfo> devices_;
  std::vector<std::optional<Report>> latest_;
  std::vector<std::shared_ptr<ClientSession>> fanout_;  // reused by publish()
  ServerStats stats_;
  // Separate budgets, so that a client connecting in a loop cannot hide the drops.
  LogBudget connection_log_;  // connects, disconnects
  LogBudget drop_log_;        // refusals, drops for not reading or for bad requests
  LogBudget request_log_;     // bad requests
  bool stopped_ = false;
  std::atomic<std::size_t> backlog_{0};
};

}  // namespace imud::daemon
