#pragma once
// The TCP server's settings (--listen and [clients] in the configuration file): beside the other
// settings, so that the configuration does not depend on the server.

#include "gpsd_protocol.hpp"
#include "listen_address.hpp"
#include "protocol_session.hpp"

#include <chrono>
#include <cstddef>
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
  /// Bad requests in a row before a client is disconnected (see ProtocolLimits).
  int max_bad_requests = kDefaultMaxBadRequests;
  /// A client that has sent no request this long after connecting is closed (0: never), so that
  /// sockets held open without a word cannot keep the max_clients slots from everyone else.
  std::chrono::milliseconds idle_timeout{std::chrono::seconds(60)};
};

}  // namespace imud::daemon
