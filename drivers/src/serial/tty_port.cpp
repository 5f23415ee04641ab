#include "imud/drivers/serial/serial_port.hpp"

#include "tty_baud.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace imud::drivers {

namespace {


class TtyTransport final : public Transport {
 public:
  TtyTransport(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  ~TtyTransport() override { ::close(fd_); }
  TtyTransport(const TtyTransport&) = delete;
  TtyTransport& operator=(const TtyTransport&) = delete;

  std::size_t read(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) override {
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(timeout.count()));
    if (r < 0) {
      if (errno == EINTR) return 0;
      throw TransportError(path_ + ": poll failed: " + std::strerror(errno));
    }
    if (r == 0) return 0;
    const auto n = ::read(fd_, buffer.data(), buffer.size());
    if (n > 0) return static_cast<std::size_t>(n);
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
    // EOF or EIO: the other end (pty master, USB device) is gone.
    throw TransportError(path_ + (n == 0 ? ": closed" : ": read failed: " + std::string(std::strerror(errno))));
  }

  void write(std::span<const std::uint8_t> bytes) override {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const auto n = ::write(fd_, bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw TransportError(path_ + ": write failed: " + std::strerror(errno));
      done += static_cast<std::size_t>(n);
    }
  }

 private:
  int fd_;
  std::string path_;
};

}  // namespace

std::unique_ptr<Transport> open_tty(const std::string& path, const SerialSettings& settings) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw TransportError(path + ": cannot open: " + std::strerror(errno));
  auto transport = std::make_unique<TtyTransport>(fd, path);
  termios t{};
  if (::tcgetattr(fd, &t) != 0) throw TransportError(path + ": not a terminal: " + std::strerror(errno));
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | PARODD);
  if (settings.stop_bits == 2) t.c_cflag |= CSTOPB;
  if (settings.parity != 'n') t.c_cflag |= PARENB | (settings.parity == 'o' ? PARODD : 0);
  if (::tcsetattr(fd, TCSANOW, &t) != 0) throw TransportError(path + ": cannot configure: " + std::strerror(errno));
  // The speed last and by number, so every rate works, not only those with a Bnnn constant.
  if (settings.baud <= 0) throw TransportError(path + ": baud must be > 0, got " + std::to_string(settings.baud));
  if (const int err = set_tty_baud(fd, settings.baud); err != 0)
    throw TransportError(path + ": cannot set " + std::to_string(settings.baud) + " baud: " + std::strerror(err));
  return transport;
}

}  // namespace imud::drivers
