#include "build_info.hpp"

#include "build_info_text.hpp"

// Only the version macros: each of these headers is small or stops at its declarations.
#include <hidapi/hidapi.h>
#include <libserialport.h>
#include <mosquitto.h>
#include <spdlog/version.h>
#include <toml++/impl/version.h>
#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <boost/version.hpp>
#include <nlohmann/json_fwd.hpp>

namespace imud::build_info {

namespace {

std::string dotted(int major, int minor, int patch) {
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(patch);
}

}  // namespace

std::string_view device_uris() { return generated::kDeviceUris; }

std::string version_text(std::string_view program) {
  std::string text = std::string(program) + " " + std::string(generated::kVersion) + "\n";
  text += generated::kGitRevision.empty()
              ? std::string("git revision: none (not built from a git checkout)\n")
              : "git revision: " + std::string(generated::kGitRevision) + "\n";
  text += "built against:";
  const std::pair<const char*, std::string> libraries[] = {
      {"Eigen", dotted(EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
      {"spdlog", dotted(SPDLOG_VER_MAJOR, SPDLOG_VER_MINOR, SPDLOG_VER_PATCH)},
      {"CLI11", CLI11_VERSION},
      {"toml++", dotted(TOML_LIB_MAJOR, TOML_LIB_MINOR, TOML_LIB_PATCH)},
      {"nlohmann-json",
       dotted(NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR, NLOHMANN_JSON_VERSION_PATCH)},
      {"Boost", dotted(BOOST_VERSION / 100000, BOOST_VERSION / 100 % 1000, BOOST_VERSION % 100)},
      {"libserialport", SP_PACKAGE_VERSION_STRING},
      {"hidapi", HID_API_VERSION_STR},
      {"libmosquitto", dotted(LIBMOSQUITTO_MAJOR, LIBMOSQUITTO_MINOR, LIBMOSQUITTO_REVISION)},
  };
  for (const auto& [name, version] : libraries) text += "\n  " + std::string(name) + " " + version;
  return text;
}

}  // namespace imud::build_info
