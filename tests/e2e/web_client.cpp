#include "web_client.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <random>

namespace imud::e2e {

int connect_loopback(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return -1;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

std::string http_exchange(std::uint16_t port, const std::string& request, std::chrono::milliseconds timeout) {
  const int fd = connect_loopback(port);
  if (fd < 0) return {};
  std::size_t sent = 0;
  while (sent < request.size()) {
    const ssize_t n = ::send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;
    sent += static_cast<std::size_t>(n);
  }
  std::string got;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  char chunk[4096];
  while (std::chrono::steady_clock::now() < deadline) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 20) <= 0) continue;
    const ssize_t n = ::recv(fd, chunk, sizeof chunk, 0);
    if (n <= 0) break;
    got.append(chunk, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return got;
}

int http_status(const std::string& response) {
  if (response.rfind("HTTP/1.1 ", 0) != 0 || response.size() < 12) return 0;
  return std::atoi(response.substr(9, 3).c_str());
}

WebSocketClient::WebSocketClient(std::uint16_t port, std::optional<std::string> origin) {
  fd_ = connect_loopback(port);
  if (fd_ < 0) {
    closed_ = true;
    return;
  }
  std::string request = "GET /ws HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                        "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                        "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n";
  if (origin) request += "Origin: " + *origin + "\r\n";
  request += "\r\n";
  ::send(fd_, request.data(), request.size(), MSG_NOSIGNAL);
}

WebSocketClient::~WebSocketClient() {
  if (fd_ >= 0) ::close(fd_);
}

bool WebSocketClient::fill(std::chrono::milliseconds timeout) {
  if (closed_) return false;
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return true;
  char chunk[65536];
  const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
  if (n <= 0) {
    closed_ = true;
    return false;
  }
  buffer_.append(chunk, static_cast<std::size_t>(n));
  return true;
}

int WebSocketClient::handshake_status(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!upgraded_ && head_.empty()) {
    const auto end = buffer_.find("\r\n\r\n");
    if (end != std::string::npos) {
      head_ = buffer_.substr(0, end);
      buffer_.erase(0, end + 4);
      upgraded_ = http_status(head_) == 101;
      break;
    }
    if (std::chrono::steady_clock::now() >= deadline || !fill(std::chrono::milliseconds(20))) break;
  }
  if (head_.empty()) head_ = buffer_;  // a response without an end (or none)
  return http_status(head_);
}

bool WebSocketClient::send_text(const std::string& text, std::chrono::milliseconds timeout) {
  thread_local std::mt19937 rng(1);  // the tests send from several threads
  std::string frame;
  frame += static_cast<char>(0x81);
  const std::size_t n = text.size();
  if (n < 126) {
    frame += static_cast<char>(0x80 | n);
  } else if (n < 65536) {
    frame += static_cast<char>(0x80 | 126);
    frame += static_cast<char>(n >> 8);
    frame += static_cast<char>(n & 0xff);
  } else {
    frame += static_cast<char>(0x80 | 127);
    for (int i = 7; i >= 0; --i) frame += static_cast<char>((n >> (8 * i)) & 0xff);
  }
  char mask[4];
  for (auto& m : mask) m = static_cast<char>(rng());
  frame.append(mask, 4);
  for (std::size_t i = 0; i < n; ++i) frame += static_cast<char>(text[i] ^ mask[i % 4]);
  std::size_t sent = 0;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (sent < frame.size()) {
    pollfd p{fd_, POLLOUT, 0};
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0 || ::poll(&p, 1, static_cast<int>(left.count())) <= 0) return false;
    const ssize_t k = ::send(fd_, frame.data() + sent, frame.size() - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) continue;
    if (k <= 0) {
      closed_ = true;
      return false;
    }
    sent += static_cast<std::size_t>(k);
  }
  return true;
}

std::optional<std::string> WebSocketClient::next_message(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::string message;
  while (true) {
    // One frame from the buffer, if it is all there (a server's frames are not masked).
    if (buffer_.size() >= 2) {
      const auto b = [&](std::size_t i) { return static_cast<unsigned char>(buffer_[i]); };
      std::size_t len = b(1) & 0x7f, at = 2;
      bool whole = true;
      if (len == 126) {
        whole = buffer_.size() >= 4;
        if (whole) len = (std::size_t{b(2)} << 8) | b(3), at = 4;
      } else if (len == 127) {
        whole = buffer_.size() >= 10;
        if (whole) {
          len = 0;
          for (std::size_t i = 2; i < 10; ++i) len = (len << 8) | b(i);
          at = 10;
        }
      }
      if (whole && buffer_.size() >= at + len) {
        const unsigned opcode = b(0) & 0x0f;
        const bool fin = (b(0) & 0x80) != 0;
        if (opcode == 1 || opcode == 0) message.append(buffer_, at, len);
        buffer_.erase(0, at + len);
        if (opcode == 8) {
          closed_ = true;
          return std::nullopt;
        }
        if ((opcode == 1 || opcode == 0) && fin) return message;
        continue;
      }
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0 || !fill(std::min(left, std::chrono::milliseconds(50)))) return std::nullopt;
  }
}

}  // namespace imud::e2e
