// The bounds on what network clients can make imud spend, against the real binary: replies a
// WebSocket client never reads, idle HTTP connections and running out of file descriptors, the web
// server's answers to odd requests and foreign origins, its log under a flood, idle TCP clients,
// control bytes in log lines, and WATCH numbers out of range. Each measures what the issue it
// fixes measured (memory, CPU, log size, a well-behaved client's rate) and prints it.

#include "imud_process.hpp"
#include "web_client.hpp"

#include <gtest/gtest.h>

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace imud::e2e {
namespace {

// The sanitizer build turns UBSan on together with AddressSanitizer (scripts/test).
constexpr bool kUnderSanitizers = kAddressSanitizer;

/// CPU seconds (user + system) the process has used so far, from /proc/PID/stat.
double cpu_seconds(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close_paren = text.rfind(')');
  if (close_paren == std::string::npos) return -1;
  std::istringstream fields(text.substr(close_paren + 2));
  std::string f;
  long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> f; ++i) {
    if (i == 14) utime = std::stol(f);
    if (i == 15) stime = std::stol(f);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

/// The web server's port from "live display on http://HOST:PORT/".
std::uint16_t http_port(ImudProcess& imud) {
  if (!imud.wait_for_log("live display on http://", 60s)) return 0;
  const std::string text = imud.log();
  const auto at = text.find("live display on http://");
  const auto slash = text.find('/', at + 23);
  const auto colon = text.rfind(':', slash);
  return static_cast<std::uint16_t>(std::stoi(text.substr(colon + 1, slash - colon - 1)));
}

/// Messages a WebSocket client that reads everything receives in `duration`.
long messages_in(WebSocketClient& ws, std::chrono::milliseconds duration) {
  long n = 0;
  const auto end = std::chrono::steady_clock::now() + duration;
  while (std::chrono::steady_clock::now() < end)
    if (ws.next_message(50ms)) ++n;
  return n;
}

json web_request(std::uint16_t port, const std::string& request, const std::string& cls) {
  WebSocketClient ws(port);
  if (ws.handshake_status() != 101) return nullptr;
  ws.send_text(request);
  const auto end = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < end) {
    const auto m = ws.next_message(1s);
    if (!m) continue;
    std::istringstream lines(*m);
    std::string line;
    while (std::getline(lines, line)) {
      const json j = json::parse(line, nullptr, false);
      if (j.is_object() && j.value("class", "") == cls) return j;
    }
  }
  return nullptr;
}

// Issue 23, item 1: eight WebSocket clients send frames of 680 ?POLL; and never read.
TEST(NetworkLimitsE2e, WebSocketRepliesAreBoundedAndAClientThatDoesNotReadThemIsClosed) {
  Running r("ws-flood", {"--config", "@DIR@/imud.toml", "--http", "127.0.0.1:0"},
            "[[device]]\nuri = \"replay:@DIR@/motion.csv?loop=1\"\n");
  ASSERT_NE(r.port, 0) << r.imud->log();
  const std::uint16_t port = http_port(*r.imud);
  ASSERT_NE(port, 0) << r.imud->log();

  WebSocketClient good(port);
  ASSERT_EQ(good.handshake_status(), 101);
  ASSERT_TRUE(good.send_text("?WATCH={\"enable\":true,\"json\":true};"));
  messages_in(good, 500ms);
  const long before = messages_in(good, 2s);
  const long rss_before_kib = resident_kib(r.imud->pid());
  const double cpu_before_s = cpu_seconds(r.imud->pid());

  std::string flood;
  for (int i = 0; i < 680; ++i) flood += "?POLL;";
  std::atomic<bool> stop{false};
  std::atomic<long> frames_sent{0};
  std::vector<std::thread> attackers;
  for (int a = 0; a < 8; ++a) {
    attackers.emplace_back([&] {
      WebSocketClient ws(port);
      if (ws.handshake_status() != 101) return;
      // Never reads; sends until the socket blocks for a second (imud stopped reading it) or the
      // connection is closed.
      while (!stop && ws.send_text(flood, 1s)) ++frames_sent;
      while (!stop) std::this_thread::sleep_for(50ms);
    });
  }
  const long during = messages_in(good, 5s);
  const long rss_after_kib = resident_kib(r.imud->pid());
  const double cpu_s = cpu_seconds(r.imud->pid()) - cpu_before_s;
  stop = true;
  for (auto& t : attackers) t.join();

  std::printf("WebSocket reply flood: good client %.1f -> %.1f messages/s; imud RSS %ld -> %ld KiB; "
              "CPU %.2f s in 5 s; %ld frames of 680 POLL sent\n",
              static_cast<double>(before) / 2.0, static_cast<double>(during) / 5.0, rss_before_kib, rss_after_kib,
              cpu_s, frames_sent.load());
  EXPECT_GT(before, 50);
  // A quarter of its rate at least (a loaded test machine varies; before the fix it was 1/40).
  EXPECT_GT(static_cast<double>(during) / 5.0, 0.25 * static_cast<double>(before) / 2.0)
      << "the well-behaved client slowed down";
  if (!kAddressSanitizer) {
    EXPECT_LT(rss_after_kib - rss_before_kib, 32 * 1024) << rss_before_kib << " KiB -> " << rss_after_kib << " KiB";
  }
  const json stats = web_request(port, "?STATS;", "STATS");
  ASSERT_TRUE(stats.is_object()) << "no STATS on the WebSocket";
  EXPECT_EQ(stats.value("clients_dropped_slow", 0), 8) << stats.dump();
  EXPECT_TRUE(r.imud->wait_for_log("not reading its replies", 5s));
}

// Issue 23, item 2: 400 idle HTTP connections under a limit of 256 file descriptors.
TEST(NetworkLimitsE2e, IdleHttpConnectionsCannotExhaustDescriptorsNorMakeTheAcceptLoopsSpin) {
  for (const bool within_limit : {true, false}) {
    if (!within_limit && kUnderSanitizers) {
      // UBSan's vptr check of an object in another shared library (Boost's and libstdc++'s error
      // categories, used on every failed accept) first tests that the vtable is readable by writing
      // it into a pipe; with every descriptor taken, as here on purpose, no pipe can be made and the
      // check stops imud with a false "invalid vptr". The plain build runs this case.
      std::printf("max_connections above the descriptor limit: not run under the sanitizers\n");
      continue;
    }
    SCOPED_TRACE(within_limit ? "http.max_connections default" : "http.max_connections above the descriptor limit");
    ScratchDir dir("http-fds");
    write_text(dir.file("imud.toml"), std::string(within_limit ? "" : "[http]\nmax_connections = 1000\n") +
                                          "[[device]]\nuri = \"sim:wobble\"\n");
    ImudProcess imud("/usr/bin/prlimit",
                     {"--nofile=256:256", imud_binary(), "--config",
                      dir.file("imud.toml"), "--listen", "127.0.0.1:0", "--http", "127.0.0.1:0"},
                     dir.file("imud.log"));
    const std::uint16_t tcp_port = imud.wait_for_port();
    ASSERT_NE(tcp_port, 0) << imud.log();
    const std::uint16_t port = http_port(imud);
    ASSERT_NE(port, 0) << imud.log();

    std::vector<int> idle;
    for (int i = 0; i < 400; ++i) {
      const int fd = connect_loopback(port);
      if (fd >= 0) idle.push_back(fd);
    }
    std::this_thread::sleep_for(500ms);
    const double cpu0 = cpu_seconds(imud.pid());
    const auto log0 = imud.log().size();
    std::this_thread::sleep_for(3s);
    const double cpu_s = cpu_seconds(imud.pid()) - cpu0;
    const auto log_bytes = imud.log().size() - log0;

    // A new TCP client still gets its banner.
    std::string first;
    {
      // Past the descriptor limit the connect itself may be refused while imud sheds connections;
      // the banner is only required within the limit (checked below).
      const int fd = connect_loopback(tcp_port);
      const auto end = std::chrono::steady_clock::now() + 5s;
      char c;
      while (fd >= 0 && std::chrono::steady_clock::now() < end) {
        pollfd p{fd, POLLIN, 0};
        if (::poll(&p, 1, 50) <= 0) continue;
        if (::recv(fd, &c, 1, 0) != 1 || c == '\n') break;
        first += c;
      }
      if (fd >= 0) ::close(fd);
    }
    for (int fd : idle) ::close(fd);
    std::printf("400 idle HTTP connections, nofile 256, %s: imud CPU %.2f s in 3 s, %zu log bytes in 3 s, "
                "TCP banner: %s\n",
                within_limit ? "max_connections default" : "max_connections 1000", cpu_s,
                static_cast<std::size_t>(log_bytes), first.find("VERSION") != std::string::npos ? "yes" : "no");
    // A spinning accept loop takes a whole core (3 s of CPU in 3 s); the simulated device and its
    // filter take a little, more under the sanitizers.
    EXPECT_LT(cpu_s, 1.5) << "an accept loop spins";
    EXPECT_LT(log_bytes, 20'000u) << "the log is flooded";
    if (within_limit) {
      EXPECT_NE(first.find("\"class\":\"VERSION\""), std::string::npos) << first;
    } else {
      EXPECT_NE(imud.log().find("accepting again in"), std::string::npos) << imud.log().substr(0, 4000);
    }
    imud.signal(SIGTERM);
    EXPECT_EQ(imud.wait_exit(), 0);
  }
}

// Issue 23, item 8: a directory is not a file, the HTTP log is rate-limited, origins are checked.
TEST(NetworkLimitsE2e, WebServerAnswersDirectoriesFloodsAndForeignOrigins) {
  Running r("web-side", {"--config", "@DIR@/imud.toml", "--http", "127.0.0.1:0"},
            "[http]\nmodules = \"@DIR@/modules\"\nallowed_origins = [\"http://dashboard.example:3000\"]\n"
            "[[device]]\nuri = \"sim:wobble\"\n");
  ASSERT_NE(r.port, 0) << r.imud->log();
  std::filesystem::create_directories(r.dir.path() / "modules/three/examples/jsm/controls");
  write_text(r.dir.file("modules/three/examples/jsm/controls/OrbitControls.js"), "export {};\n");
  const std::uint16_t port = http_port(*r.imud);
  ASSERT_NE(port, 0) << r.imud->log();

  const auto request = [](const std::string& method, const std::string& target) {
    return method + " " + target + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n";
  };
  EXPECT_EQ(http_status(http_exchange(port, request("GET", "/vendor/three/examples/jsm/controls"))), 404);
  EXPECT_EQ(http_status(http_exchange(port, request("HEAD", "/vendor/three/examples/jsm/controls"))), 404);
  EXPECT_EQ(http_status(http_exchange(port, request("GET", "/vendor/three/examples/jsm/controls/OrbitControls.js"))),
            200);

  // Origins: none (not a browser), the page's own, a configured one: 101. Any other: 403.
  for (const auto& [origin, status] :
       std::vector<std::pair<std::optional<std::string>, int>>{{std::nullopt, 101},
                                                               {"http://127.0.0.1:" + std::to_string(port), 101},
                                                               {"http://dashboard.example:3000", 101},
                                                               {"http://evil.example", 403},
                                                               {"null", 403}}) {
    WebSocketClient ws(port, origin);
    EXPECT_EQ(ws.handshake_status(), status) << origin.value_or("(no Origin)");
  }

  // Floods of bad requests and bad handshakes: the log grows by a budget, not a line each.
  const auto log0 = r.imud->log().size();
  const auto t0 = std::chrono::steady_clock::now();
  int bad = 0;
  while (std::chrono::steady_clock::now() - t0 < 3s) {
    http_exchange(port, "GARBAGE\r\n\r\n", 1s);
    http_exchange(port,
                  "GET /ws HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                  "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 7\r\n\r\n",
                  1s);
    bad += 2;
  }
  const std::string log = r.imud->log().substr(log0);
  std::printf("%d bad HTTP requests and handshakes in 3 s: %zu log bytes, %ld + %ld lines\n", bad, log.size(),
              count_of(log, "bad HTTP request"), count_of(log, "handshake failed"));
  EXPECT_GT(bad, 100);
  EXPECT_LE(count_of(log, "bad HTTP request") + count_of(log, "handshake failed"), 20) << log.substr(0, 2000);
  EXPECT_EQ(http_status(http_exchange(port, request("GET", "/"))), 200) << "still serving";
}

// Issue 23, item 9: idle TCP clients cannot hold every slot; control bytes do not reach the log raw.
TEST(NetworkLimitsE2e, IdleTcpClientsAreClosedAndTheRefusalSaysSo) {
  Running r("idle-tcp", {"--config", "@DIR@/imud.toml"},
            "[clients]\nmax = 3\nidle_timeout_s = 2\n[[device]]\nuri = \"sim:wobble\"\n");
  ASSERT_NE(r.port, 0) << r.imud->log();
  Client talker(r.port);
  talker.send("?DEVICES;\n");
  ASSERT_TRUE(talker.next_of("DEVICES").is_object());
  const int silent1 = connect_loopback(r.port), silent2 = connect_loopback(r.port);
  std::this_thread::sleep_for(300ms);
  const std::string refused = http_exchange(r.port, "", 2s);  // a fourth: refused at once
  EXPECT_NE(refused.find("too many clients (at most 3; a client that sends no request within 2 s is closed)"),
            std::string::npos)
      << refused;

  std::this_thread::sleep_for(3s);
  for (const int fd : {silent1, silent2}) {
    char chunk[4096];
    ssize_t n;
    while ((n = ::recv(fd, chunk, sizeof chunk, MSG_DONTWAIT)) > 0) {
    }
    EXPECT_EQ(n, 0) << "a silent client is still connected";
    ::close(fd);
  }
  // The one that spoke is still served, and a new client gets a slot.
  talker.send("?VERSION;\n");
  EXPECT_TRUE(talker.next_of("VERSION").is_object());
  Client next(r.port);
  next.send("?STATS;\n");
  const json stats = next.next_of("STATS");
  EXPECT_EQ(stats.value("clients_dropped_idle", 0), 2) << stats.dump();

  // ESC and CR from a client are escaped in the log line that quotes them.
  next.send("?\x1b[2J\rforged line;\n");
  EXPECT_TRUE(next.next_of("ERROR").is_object());
  ASSERT_TRUE(r.imud->wait_for_log("forged line", 5s));
  const std::string log = r.imud->log();
  EXPECT_EQ(log.find('\x1b'), std::string::npos) << "a raw ESC in the log";
  EXPECT_EQ(log.find('\r'), std::string::npos) << "a raw CR in the log";
  EXPECT_NE(log.find("\\x1b[2J\\x0dforged line"), std::string::npos) << log;
}

// Issue 23, item 5 (WATCH): every WATCH number has a range; out of it, an ERROR naming key, value, range.
TEST(NetworkLimitsE2e, WatchRateOutOfRangeIsRefusedWithTheRange) {
  Running r("watch-range", {"--config", "@DIR@/imud.toml"}, "[[device]]\nuri = \"replay:@DIR@/motion.csv?loop=1\"\n");
  ASSERT_NE(r.port, 0) << r.imud->log();
  Client c(r.port);
  for (const std::string rate : {"1e-12", "2000000", "-1"}) {
    c.send("?WATCH={\"enable\":true,\"json\":true,\"rate\":" + rate + "}\n");
    const json e = c.next_of("ERROR");
    const std::string message = e.value("message", "");
    EXPECT_NE(message.find("'rate'"), std::string::npos) << message;
    EXPECT_NE(message.find("0.01..1000000 Hz"), std::string::npos) << message;
  }
  // Nothing was enabled by the refused requests: no ATT arrives.
  EXPECT_FALSE(c.tcp.read_line(1s).has_value());
  // A rate in range streams at that rate (1 kHz replay, 10 Hz asked: one ATT every 0.1 s of data).
  c.send("?WATCH={\"enable\":true,\"json\":true,\"rate\":10}\n");
  json first = c.next_of("ATT"), second = c.next_of("ATT");
  EXPECT_EQ(second.value("imud_t_ns", std::int64_t{0}) - first.value("imud_t_ns", std::int64_t{0}), 100'000'000);
}

}  // namespace
}  // namespace imud::e2e
