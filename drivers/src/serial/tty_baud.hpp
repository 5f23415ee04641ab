#pragma once
// Any baud rate on a Linux terminal, through the kernel's termios2 interface (BOTHER), for the
// rates that have no Bnnn constant (250000, 1000000 and the like). In its own file because the
// kernel's <asm/termbits.h> cannot be included beside glibc's <termios.h>.

namespace imud::drivers {

/// Sets the input and output speed of the terminal `fd` to `baud` exactly, keeping every other
/// setting. Returns 0, or the errno of the failing ioctl.
int set_tty_baud(int fd, int baud);

/// The output speed the terminal `fd` is set to, in baud; -1 (errno set) when it cannot be read.
int tty_baud(int fd);

}  // namespace imud::drivers
