// Hostile clients against the real imud binary, all at once, while one ordinary client watches at
// full rate: one that never reads, an endless line, binary garbage, malformed JSON, hundreds
// connecting and leaving in a loop, one that says nothing, and one client too many. The ordinary
// client must lose no report, the daemon's memory must stay bounded, and STATS must count each case.

#include "imud_process.hpp"
#include "web_client.hpp"

#include <gtest/gtest.h>

#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <fstream>
#include <random>
#include <thread>

namespace imud::e2e {
namespace {

constexpr int kMaxClients = 24;

constexpr int kMaxBadRequests = 8;
constexpr int kQueueLimitLines = 8192;

void send_all(int fd, const std::string& bytes) {
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = ::send(fd, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) return;  // the daemon hung up: that is one of the outcomes tested
    sent += static_cast<std::size_t>(n);
  }
}

/// Everything the daemon sends until it closes the connection or `timeout` passes.
struct Received {
  std::string text;
  bool closed_by_daemon = false;
};
Received read_until_closed(int fd, std::chrono::milliseconds timeout) {
  Received r;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  char chunk[4096];
  while (std::chrono::steady_clock::now() < deadline) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    const ssize_t n = ::recv(fd, chunk, sizeof chunk, 0);
    if (n <= 0) {
      r.closed_by_daemon = true;
      break;
    }
    r.text.append(chunk, static_cast<std::size_t>(n));
  }
  return r;
}

/// The first line the daemon sends ("" when it sends none within `timeout`).
std::string first_line(int fd, std::chrono::milliseconds timeout) {
  std::string text;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  char c;
  while (std::chrono::steady_clock::now() < deadline) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    if (::recv(fd, &c, 1, 0) != 1 || c == '\n') break;
    text += c;
  }
  return text;
}

TEST(HostileClientsE2e, EveryoneElseKeepsFullRateAndEachCaseIsCounted) {
  Running r("hostile", {"--config", "@DIR@/imud.toml"},
            "[clients]\nqueue_limit = " + std::to_string(kQueueLimitLines) + "\nsend_buffer_bytes = 16384\nmax = " + std::to_string(kMaxClients) +
                "\nmax_bad_requests = " + std::to_string(kMaxBadRequests) +
                "\n[[device]]\nuri = \"replay:@DIR@/motion.csv?loop=1\"\n");
  ASSERT_NE(r.port, 0) << r.imud->log();

  // The ordinary client: every ATT of the 1 kHz stream, checked for gaps in the device time.
  Client good(r.port);
  good.send("?WATCH={\"enable\":true,\"json\":true}\n");
  ASSERT_TRUE(good.next_of("ATT").is_object());
  std::atomic<bool> stop_reading{false};
  std::atomic<long> good_atts{0}, good_gaps{0};
  std::int64_t last_t_ns = 0;
  std::thread good_reader([&] {
    while (!stop_reading) {
      std::optional<std::string> line;
      try {
        line = good.tcp.read_line(5s);
      } catch (const std::exception& e) {  // closed by the daemon: it was dropped
        ADD_FAILURE() << e.what();
        ++good_gaps;
        return;
      }
      if (!line) {
        ++good_gaps;  // five seconds without a report is a loss too
        continue;
      }
      // Only the device time, found by hand: a full JSON parse of every line is slow enough in a
      // sanitizer build on a loaded machine for this client to fall behind, which is not what is
      // tested here.
      if (line->rfind("{\"class\":\"ATT\"", 0) != 0) continue;
      const auto key = line->find("\"imud_t_ns\":");
      if (key == std::string::npos) {
        ++good_gaps;
        continue;
      }
      const auto t = std::stoll(line->substr(key + 12));
      if (last_t_ns != 0 && t - last_t_ns != 1'000'000) ++good_gaps;
      last_t_ns = t;
      ++good_atts;
    }
  });
  const long rss_before_kib = resident_kib(r.imud->pid());

  // One that never reads: asks for everything, then lets its buffers fill.
  const int never_reads = connect_loopback(r.port);
  send_all(never_reads, "?WATCH={\"enable\":true,\"json\":true,\"imu\":true}\n");

  // One that says nothing after connecting.
  const int silent = connect_loopback(r.port);

  // An endless line: 8 MiB without a newline, then a newline and a good request.
  std::thread endless([&] {
    const int fd = connect_loopback(r.port);
    const std::string block(64 * 1024, 'a');
    for (int i = 0; i < 128; ++i) send_all(fd, block);
    send_all(fd, "\n?VERSION;\n");
    const Received got = read_until_closed(fd, 3s);
    EXPECT_FALSE(got.closed_by_daemon) << got.text;
    EXPECT_EQ(count_of(got.text, "request too long"), 1) << got.text;
    EXPECT_EQ(count_of(got.text, "\"class\":\"VERSION\""), 2) << got.text;  // banner and reply
    ::close(fd);
  });

  // Malformed JSON, answered, and the connection is still good for the next request.
  std::thread bad_json([&] {
    const int fd = connect_loopback(r.port);
    send_all(fd, "?WATCH={\"enable\":tru}\n?WATCH={\"rate\":\"fast\"}\n?DEVICES;\n");
    const Received got = read_until_closed(fd, 2s);
    EXPECT_FALSE(got.closed_by_daemon);
    EXPECT_NE(got.text.find("WATCH: malformed JSON"), std::string::npos) << got.text;
    EXPECT_NE(got.text.find("'rate' must be a number"), std::string::npos) << got.text;
    EXPECT_NE(got.text.find("\"class\":\"DEVICES\""), std::string::npos) << got.text;
    ::close(fd);
  });

  // Binary garbage: the daemon hangs up after kMaxBadRequests bad requests in a row.
  std::thread garbage([&] {
    const int fd = connect_loopback(r.port);
    std::mt19937 rng(9);
    std::string bytes(256 * 1024, '\0');
    for (auto& b : bytes) b = static_cast<char>(rng());
    send_all(fd, bytes);
    const Received got = read_until_closed(fd, 10s);
    EXPECT_TRUE(got.closed_by_daemon);
    ::close(fd);
  });

  // Hundreds connecting and leaving in a loop, half of them without reading the banner.
  std::thread churn([&] {
    for (int i = 0; i < 300; ++i) {
      const int fd = connect_loopback(r.port);
      if (fd < 0) continue;
      if (i % 2 == 0) read_until_closed(fd, 0ms);
      ::close(fd);
    }
  });

  endless.join();
  bad_json.join();
  garbage.join();
  churn.join();

  // One client too many: fill the remaining slots with silent clients; the next is refused.
  std::vector<int> fillers;
  std::string refused_text;
  for (int i = 0; i < kMaxClients + 4 && refused_text.empty(); ++i) {
    const int fd = connect_loopback(r.port);
    ASSERT_GE(fd, 0);
    const std::string line = first_line(fd, 10s);
    if (line.find("VERSION") != std::string::npos)
      fillers.push_back(fd);
    else
      refused_text = line;
  }
  EXPECT_NE(refused_text.find("too many clients"), std::string::npos) << refused_text;
  for (int fd : fillers) ::close(fd);

  // The quiet one is still connected: its banner, then nothing, and no hang-up (recv 0).
  {
    char chunk[4096];
    ssize_t n;
    std::string got;
    while ((n = ::recv(silent, chunk, sizeof chunk, MSG_DONTWAIT)) > 0) got.append(chunk, static_cast<std::size_t>(n));
    EXPECT_TRUE(n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) << "the silent client was closed: " << got;
    EXPECT_EQ(count_of(got, "\"class\":\"VERSION\""), 1) << got;
  }

  EXPECT_TRUE(r.imud->wait_for_log("dropped: not reading", 60s));
  // Let the ordinary client read a little more after the storm, then stop it.
  const long atts_after_storm = good_atts.load();
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (good_atts.load() < atts_after_storm + 500 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  stop_reading = true;
  good_reader.join();
  const long rss_after_kib = resident_kib(r.imud->pid());
  good.tcp.close();  // not reading any more: it must not be dropped as slow in the counts below

  std::printf("hostile clients: the ordinary client got %ld ATT with %ld gaps; imud RSS %ld KiB before, %ld KiB after\n",
              good_atts.load(), good_gaps.load(), rss_before_kib, rss_after_kib);
  EXPECT_GT(good_atts.load(), atts_after_storm + 400);
  EXPECT_EQ(good_gaps.load(), 0) << "the ordinary client lost reports";
  // 8 MiB of one line and 256 KiB of garbage were sent: none of it may have been kept. What may
  // grow is the configured bound, the never-reading client's queue (lines of at most 1 KiB, which
  // malloc need not hand back after the drop), plus 4 MiB. (Not under AddressSanitizer, whose
  // quarantine keeps freed memory resident by design, up to 256 MiB; its leak check at exit
  // stands in for this there.)
  if (!kAddressSanitizer) {
    EXPECT_LT(rss_after_kib - rss_before_kib, kQueueLimitLines + 4 * 1024)
        << rss_before_kib << " KiB -> " << rss_after_kib << " KiB";
  }

  Client observer(r.port);
  observer.send("?STATS;\n");
  const json stats = observer.next_of("STATS");
  EXPECT_GE(stats.value("clients_accepted", 0), 300 + kMaxClients) << stats.dump();
  EXPECT_GE(stats.value("clients_refused", 0), 1) << stats.dump();
  EXPECT_EQ(stats.value("clients_dropped_slow", 0), 1) << stats.dump();
  EXPECT_EQ(stats.value("clients_dropped_bad", 0), 1) << stats.dump();
  // The endless line (1), the malformed WATCHes (2) and the garbage (kMaxBadRequests).
  EXPECT_EQ(stats.value("requests_bad", 0), 3 + kMaxBadRequests) << stats.dump();
  EXPECT_EQ(stats.value("clients", 0), 2) << stats.dump();  // silent and observer

  // The log is not flooded by the churn: connections are logged within a budget.
  const std::string log = r.imud->log();
  // 300 churning clients would be 600 lines; the budget allows 10 per 10 s.
  EXPECT_LT(count_of(log, "connected ("), 60) << "connection lines in the log";
  ::close(silent);
  ::close(never_reads);
}

}  // namespace
}  // namespace imud::e2e
