#pragma once
// A small blocking line client for imuctl: connect to HOST:PORT, send requests, read lines with a
// timeout. POSIX sockets, no event loop: one client, one thread.

#include <chrono>
#include <optional>
#include <string>
#include <string_view>

namespace imud::daemon {

class TcpLineClient {
 public:
  TcpLineClient() = default;
  ~TcpLineClient();
  TcpLineClient(const TcpLineClient&) = delete;
  TcpLineClient& operator=(const TcpLineClient&) = delete;

  /// Throws std::runtime_error with a message fit for a person ("cannot connect to 127.0.0.1:2948:
  /// Connection refused (is imud running?)").
  void connect(const std::string& host, std::uint16_t port, std::chrono::milliseconds timeout);
  void send(std::string_view text);
  /// The next line without CR LF; nullopt on timeout. Throws std::runtime_error when the connection
  /// closes.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout);
  void close();
  bool connected() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
  std::string buffer_;
  std::string peer_;
};

}  // namespace imud::daemon
