#include "tty_baud.hpp"

#include <asm/termbits.h>
#include <sys/ioctl.h>

#include <cerrno>

namespace imud::drivers {

int set_tty_baud(int fd, int baud) {
  termios2 t{};
  if (::ioctl(fd, TCGETS2, &t) != 0) return errno;
  // BOTHER: the speed is the number in c_ispeed / c_ospeed, not one of the Bnnn codes.
  t.c_cflag &= ~static_cast<tcflag_t>(CBAUD | (CBAUD << IBSHIFT));
  t.c_cflag |= BOTHER | (BOTHER << IBSHIFT);
  t.c_ispeed = static_cast<speed_t>(baud);
  t.c_ospeed = static_cast<speed_t>(baud);
  if (::ioctl(fd, TCSETS2, &t) != 0) return errno;
  return 0;
}

int tty_baud(int fd) {
  termios2 t{};
  if (::ioctl(fd, TCGETS2, &t) != 0) return -1;
  return static_cast<int>(t.c_ospeed);
}

}  // namespace imud::drivers
