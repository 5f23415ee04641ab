#pragma once
// Settings of the live display's web server (`--http HOST:PORT`, `[http]` in the config file).
// Kept apart from the server itself so the configuration does not pull in Boost.

#include "listen_address.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace imud::daemon {

inline constexpr std::uint16_t kDefaultHttpPort = 8948;

struct HttpOptions {
  ListenAddress listen{"127.0.0.1", kDefaultHttpPort};
  /// The page (index.html, app code, styles). Empty: the source tree's web/ folder.
  std::string web_root;
  /// npm's node_modules with three.js and uPlot. Empty: the source tree's node_modules/.
  std::string modules_root;
  /// Messages queued per browser (one per device batch); when full, the oldest report message is
  /// dropped and counted. 64 is about half a second of a 60 Hz page watching two devices.
  std::size_t queue_limit = 64;
  /// Live displays (WebSockets) at once; one more is answered 503. A display is a human watching:
  /// dozens at once means something else is connecting.
  std::size_t max_browsers = 32;
  /// HTTP connections at once that are not (yet) live displays: page loads, keep-alive
  /// connections, handshakes. One more is answered 503 and closed, so idle connections cannot use
  /// up the process's file descriptors.
  std::size_t max_connections = 64;
  /// Origins allowed to open the live stream (/ws) besides the page's own, as a browser sends them
  /// ("http://host:port"): a page served from elsewhere that embeds the stream.
  std::vector<std::string> allowed_origins;
};

/// The directories compiled in as defaults (the source tree), used where the options leave them empty.
std::string default_web_root();
std::string default_modules_root();

}  // namespace imud::daemon
