#include "http_files.hpp"

#include <array>
#include <utility>

namespace imud::daemon {

namespace {

constexpr std::string_view kVendorPrefix = "/vendor/";
// The parts of node_modules the page loads; nothing else there is served.
constexpr std::array<std::string_view, 3> kVendorFolders{"three/build/", "three/examples/jsm/", "uplot/dist/"};

bool plain_segment(std::string_view s) {
  if (s.empty() || s.front() == '.') return false;
  for (const char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

/// "a/b/c.js" with every segment plain.
bool plain_relative_path(std::string_view p) {
  while (true) {
    const auto slash = p.find('/');
    if (!plain_segment(p.substr(0, slash))) return false;
    if (slash == std::string_view::npos) return true;
    p.remove_prefix(slash + 1);
  }
}

}  // namespace

std::string content_type_for(std::string_view path) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 9> kTypes{{
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".map", "application/json"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".ico", "image/x-icon"},
  }};
  for (const auto& [ext, type] : kTypes)
    if (path.size() >= ext.size() && path.substr(path.size() - ext.size()) == ext) return std::string(type);
  return "application/octet-stream";
}

std::optional<StaticFile> resolve_static_file(std::string_view target, const std::string& web_root,
                                              const std::string& modules_root) {
  target = target.substr(0, target.find_first_of("?#"));
  if (target.empty() || target.front() != '/') return std::nullopt;
  if (target == "/") target = "/index.html";
  if (target.substr(0, kVendorPrefix.size()) == kVendorPrefix) {
    const std::string_view rel = target.substr(kVendorPrefix.size());
    bool allowed = false;
    for (const auto folder : kVendorFolders) allowed = allowed || rel.substr(0, folder.size()) == folder;
    if (!allowed || !plain_relative_path(rel)) return std::nullopt;
    return StaticFile{modules_root + "/" + std::string(rel), content_type_for(rel)};
  }
  const std::string_view rel = target.substr(1);
  if (!plain_relative_path(rel)) return std::nullopt;
  return StaticFile{web_root + "/" + std::string(rel), content_type_for(rel)};
}

}  // namespace imud::daemon
