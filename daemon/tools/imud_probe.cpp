// imud_probe: measures a running imud from the client side (not part of the daemon).
//   imud_probe PORT CLIENTS SECONDS
// Connects CLIENTS clients with ?WATCH={"enable":true,"json":true,"timing":true}, reads for
// SECONDS, and prints, over all ATT lines received, the latency from the sample entering the
// tracker (imud_t_in_ns, steady_clock = CLOCK_MONOTONIC) to recv() returning the line here, as
// p50 / p99 / max, plus the ATT count and the lines per second per client.

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

namespace {

long long monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<long long>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: imud_probe PORT CLIENTS SECONDS\n");
    return 2;
  }
  const int port = std::atoi(argv[1]);
  const int clients = std::atoi(argv[2]);
  const double seconds = std::atof(argv[3]);
  std::vector<pollfd> fds;
  std::vector<std::string> buffers(static_cast<std::size_t>(clients));
  for (int i = 0; i < clients; ++i) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      std::perror("connect");
      return 1;
    }
    const char* watch = "?WATCH={\"enable\":true,\"json\":true,\"timing\":true};\n";
    if (::send(fd, watch, std::strlen(watch), 0) < 0) return 1;
    fds.push_back(pollfd{fd, POLLIN, 0});
  }
  std::vector<long long> latencies;
  latencies.reserve(1 << 22);
  long long closed = 0, atts = 0;
  const long long start = monotonic_ns();
  const long long warmup_end = start + 1'000'000'000LL;  // skip connection set-up
  const long long end = start + static_cast<long long>(seconds * 1e9) + 1'000'000'000LL;
  char chunk[1 << 16];
  while (monotonic_ns() < end) {
    if (::poll(fds.data(), fds.size(), 100) <= 0) continue;
    for (std::size_t i = 0; i < fds.size(); ++i) {
      if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = ::recv(fds[i].fd, chunk, sizeof chunk, 0);
      const long long now = monotonic_ns();
      if (n <= 0) {
        ++closed;
        fds[i].fd = -fds[i].fd - 1;  // poll ignores negative fds
        continue;
      }
      std::string& b = buffers[i];
      b.append(chunk, static_cast<std::size_t>(n));
      std::size_t pos;
      while ((pos = b.find('\n')) != std::string::npos) {
        const auto key = b.find("\"imud_t_in_ns\":");
        if (key != std::string::npos && key < pos && b.compare(0, 14, "{\"class\":\"ATT\"") == 0) {
          const long long t_in = std::atoll(b.c_str() + key + 15);
          if (now >= warmup_end) {
            latencies.push_back(now - t_in);
            ++atts;
          }
        }
        b.erase(0, pos + 1);
      }
    }
  }
  std::sort(latencies.begin(), latencies.end());
  auto pct = [&](double p) {
    if (latencies.empty()) return 0.0;
    return static_cast<double>(latencies[static_cast<std::size_t>(p * static_cast<double>(latencies.size() - 1))]) / 1e3;
  };
  std::printf("clients %d  ATT %lld (%.0f/s per client)  closed %lld  latency us: p50 %.1f  p99 %.1f  max %.1f\n",
              clients, atts, static_cast<double>(atts) / seconds / clients, closed, pct(0.5), pct(0.99), pct(1.0));
  return 0;
}
