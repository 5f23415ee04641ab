#pragma once
// HOST:PORT as --listen and the config file write it: "127.0.0.1:2948", "localhost:2948",
// "0.0.0.0:2948", "[::1]:2948". Port 0 asks the kernel for a free port (the daemon logs the one it got).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace imud::daemon {

inline constexpr std::uint16_t kDefaultPort = 2948;  // gpsd's 2947 plus one, so both can run

struct ListenAddress {
  std::string host = "127.0.0.1";
  std::uint16_t port = kDefaultPort;

  std::string text() const;
};

/// nullopt for anything that is not HOST:PORT with a port in 0..65535.
std::optional<ListenAddress> parse_listen_address(std::string_view text);

}  // namespace imud::daemon
