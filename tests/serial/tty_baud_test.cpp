// Baud rates on the termios path (ptys and anything libserialport refuses): every rate is set by
// number, so rates without a Bnnn constant work, and the terminal reports back exactly that rate.
#include "imud/drivers/pseudo_terminal.hpp"
#include "imud/drivers/serial/serial_port.hpp"

#include <asm/termbits.h>
#include <fcntl.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <gtest/gtest.h>

namespace imud::drivers {
namespace {

// The speed the kernel holds for the terminal, read independently of the code under test.
unsigned kernel_output_baud(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) return 0;
  termios2 t{};
  const int r = ::ioctl(fd, TCGETS2, &t);
  ::close(fd);
  return r == 0 ? t.c_ospeed : 0;
}

TEST(TtyBaud, StandardAndUnusualRatesAreSetExactly) {
  PseudoTerminal pty;
  for (const int baud : {9600, 115200, 250000, 921600, 1000000, 1500000, 3000000}) {
    SerialSettings settings;
    settings.baud = baud;
    const auto port = open_tty(pty.slave_path(), settings);
    EXPECT_EQ(kernel_output_baud(pty.slave_path()), static_cast<unsigned>(baud)) << baud;
  }
}

TEST(TtyBaud, NonPositiveRateIsAClearError) {
  PseudoTerminal pty;
  SerialSettings settings;
  settings.baud = 0;
  try {
    open_tty(pty.slave_path(), settings);
    FAIL() << "baud 0 was accepted";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("baud must be > 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace imud::drivers
