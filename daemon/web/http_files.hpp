#pragma once
// Which file a GET for the page serves. Pure: maps a request target to a path under one of two
// roots, or to nothing. Only plain names are accepted (no "..", no hidden files, no percent escapes),
// so a request can never reach outside the roots; of node_modules only the folders the page loads
// are reachable.

#include <optional>
#include <string>
#include <string_view>

namespace imud::daemon {

struct StaticFile {
  std::string path;          // filesystem path
  std::string content_type;  // for the Content-Type header
};

/// "/" is index.html; "/vendor/three/build/…", "/vendor/three/examples/jsm/…" and
/// "/vendor/uplot/dist/…" come from `modules_root`; anything else from `web_root`. A query string
/// is ignored. nullopt: not a name this server serves.
std::optional<StaticFile> resolve_static_file(std::string_view target, const std::string& web_root,
                                              const std::string& modules_root);

/// Content type by file extension; "application/octet-stream" when unknown.
std::string content_type_for(std::string_view path);

}  // namespace imud::daemon
