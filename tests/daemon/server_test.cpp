// The event loop in-process: a client that never reads is dropped, another keeps receiving.

#include "server.hpp"

#include <gtest/gtest.h>

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <thread>

namespace imud::daemon {
namespace {

int connect_to(std::uint16_t port, int rcvbuf) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (rcvbuf > 0) ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  return fd;
}

TEST(Server, SlowClientIsDroppedOthersKeepReceiving) {
  asio::io_context io;
  ServerOptions options;
  options.listen = {ListenAddress{"127.0.0.1", 0}};
  options.client_queue_limit = 16;
  options.client_send_buffer_bytes = 4096;
  Server server(io, options, {DeviceInfo{"dev", "test", 1}});
  const std::uint16_t port = server.local_endpoints().at(0).port();

  const int slow = connect_to(port, 4096);
  const int fast = connect_to(port, 0);
  const std::string watch = "?WATCH={\"enable\":true,\"json\":true};";
  ASSERT_EQ(::send(slow, watch.data(), watch.size(), 0), static_cast<ssize_t>(watch.size()));
  ASSERT_EQ(::send(fast, watch.data(), watch.size(), 0), static_cast<ssize_t>(watch.size()));

  // The reader drains `fast` on its own thread, counting ATT lines.
  std::atomic<long> fast_atts{0};
  std::atomic<bool> done{false};
  std::atomic<bool> fast_watching{false};
  std::thread reader([&] {
    std::string buffer;
    char chunk[65536];
    while (!done) {
      const ssize_t n = ::recv(fast, chunk, sizeof chunk, MSG_DONTWAIT);
      if (n > 0) {
        buffer.append(chunk, static_cast<std::size_t>(n));
        std::size_t pos;
        while ((pos = buffer.find('\n')) != std::string::npos) {
          if (buffer.compare(0, 14, "{\"class\":\"ATT\"") == 0) ++fast_atts;
          if (buffer.compare(0, 16, "{\"class\":\"WATCH\"") == 0) fast_watching = true;
          buffer.erase(0, pos + 1);
        }
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
  });

  // Run until both watches are in, then publish on the loop until the slow one is gone.
  long published = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    io.run_for(std::chrono::milliseconds(2));
    if (server.stats().clients_accepted < 2 || !fast_watching) continue;
    // Keep the reading client at most a few lines behind, so only the other one can fall behind.
    if (published - fast_atts.load() > 8) continue;
    ReportBatch batch(4);
    for (Report& r : batch) {
      r.sample.timestamp_ns = published * 1'000'000;
      r.estimate = fusion::Estimate{};
      r.estimate->timestamp_ns = r.sample.timestamp_ns;
      ++published;
    }
    server.deliver(0, batch);
    if (server.stats().clients_dropped_slow == 1 && fast_atts > 100) break;
  }
  EXPECT_EQ(server.stats().clients_dropped_slow, 1u);
  EXPECT_EQ(server.stats().clients_now, 1u);
  EXPECT_GT(fast_atts.load(), 100);
  done = true;
  reader.join();
  server.stop();
  ::close(slow);
  ::close(fast);
}

}  // namespace
}  // namespace imud::daemon
