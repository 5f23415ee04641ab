#include "imud/drivers/pseudo_terminal.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace imud::drivers {

namespace {
[[noreturn]] void fail(const std::string& what) { throw std::runtime_error("pty: " + what + ": " + std::strerror(errno)); }
}  // namespace

PseudoTerminal::PseudoTerminal() {
  master_fd_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master_fd_ < 0) fail("posix_openpt");
  if (::grantpt(master_fd_) != 0 || ::unlockpt(master_fd_) != 0) {
    ::close(master_fd_);
    fail("grantpt/unlockpt");
  }
  std::array<char, 128> name{};
  if (::ptsname_r(master_fd_, name.data(), name.size()) != 0) {
    ::close(master_fd_);
    fail("ptsname");
  }
  slave_path_ = name.data();
  termios t{};
  if (::tcgetattr(master_fd_, &t) == 0) {
    ::cfmakeraw(&t);
    ::tcsetattr(master_fd_, TCSANOW, &t);
  }
  ::fcntl(master_fd_, F_SETFL, ::fcntl(master_fd_, F_GETFL) | O_NONBLOCK);
}

PseudoTerminal::~PseudoTerminal() {
  if (link_path_) {  // only if it is still ours: another pty may have taken the name over
    std::error_code ec;
    if (std::filesystem::read_symlink(*link_path_, ec) == slave_path_) std::filesystem::remove(*link_path_, ec);
  }
  if (master_fd_ >= 0) ::close(master_fd_);
}

bool PseudoTerminal::write(std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const auto n = ::write(master_fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {  // EAGAIN: buffer full; EIO: no slave open right now
      dropped_bytes_ += bytes.size() - done;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

void PseudoTerminal::create_link(const std::string& link_path) {
  std::error_code ec;
  const auto status = std::filesystem::symlink_status(link_path, ec);
  if (std::filesystem::exists(status)) {
    if (!std::filesystem::is_symlink(status))
      throw std::runtime_error("pty: " + link_path + " exists and is not a symlink; not replacing it");
    std::filesystem::remove(link_path);
  }
  std::filesystem::create_symlink(slave_path_, link_path, ec);
  if (ec) throw std::runtime_error("pty: cannot create " + link_path + ": " + ec.message());
  link_path_ = link_path;
}

}  // namespace imud::drivers
