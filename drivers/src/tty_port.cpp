#include "imud/drivers/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace imud::drivers {

namespace {

speed_t to_speed(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: return B115200;
  }
}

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
  ::cfsetispeed(&t, to_speed(settings.baud));
  ::cfsetospeed(&t, to_speed(settings.baud));
  if (::tcsetattr(fd, TCSANOW, &t) != 0) throw TransportError(path + ": cannot configure: " + std::strerror(errno));
  return transport;
}

}  // namespace imud::drivers
