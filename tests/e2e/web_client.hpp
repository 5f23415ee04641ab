#pragma once
// A minimal HTTP and WebSocket (RFC 6455) client over a raw POSIX socket, for the end-to-end tests
// of imud's web server: it can send anything (a bad Origin, a flood of requests) and stop reading
// whenever the test likes, which a browser cannot be made to do.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace imud::e2e {

/// A TCP connection to 127.0.0.1:`port`; -1 when refused.
int connect_loopback(std::uint16_t port);

/// Sends `request` on a new connection and returns everything received until the server closes
/// it or `timeout` passes.
std::string http_exchange(std::uint16_t port, const std::string& request,
                          std::chrono::milliseconds timeout = std::chrono::seconds(3));
/// The status code of an HTTP response ("HTTP/1.1 404 …" → 404), 0 when there is none.
int http_status(const std::string& response);

class WebSocketClient {
 public:
  /// Connects and sends the upgrade for /ws, with an Origin header when `origin` is given.
  WebSocketClient(std::uint16_t port, std::optional<std::string> origin = std::nullopt);
  ~WebSocketClient();
  WebSocketClient(const WebSocketClient&) = delete;
  WebSocketClient& operator=(const WebSocketClient&) = delete;

  /// The status of the handshake's response (101 when upgraded), waiting up to `timeout`.
  int handshake_status(std::chrono::milliseconds timeout = std::chrono::seconds(5));
  /// One text message, masked as a client must. False when the socket would block for `timeout`
  /// (the server is not reading) or is closed.
  bool send_text(const std::string& text, std::chrono::milliseconds timeout = std::chrono::seconds(5));
  /// The next whole text message; nullopt on timeout or when the server closed the connection.
  std::optional<std::string> next_message(std::chrono::milliseconds timeout = std::chrono::seconds(5));
  /// Whether the server has closed the connection (seen by a read returning 0 or an error).
  bool closed() const { return closed_; }
  int fd() const { return fd_; }

 private:
  /// Reads what is there (waiting up to `timeout` for something); false on close.
  bool fill(std::chrono::milliseconds timeout);

  int fd_ = -1;
  std::string buffer_;
  std::string head_;
  bool upgraded_ = false;
  bool closed_ = false;
};

}  // namespace imud::e2e
