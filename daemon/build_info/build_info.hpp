#pragma once
// What imud and imuctl say about themselves: the device URI text of --help and the --version text.
#include <string>
#include <string_view>

namespace imud::build_info {

/// The device URI schemes with one example each (docs/device-uris.txt, also in README.md and the
/// man pages), ending in a newline.
std::string_view device_uris();

/// `program VERSION`, the git revision it was built from (or that there is none), and the version
/// of each library it was compiled against, as its headers give it; several lines, no newline at
/// the end.
std::string version_text(std::string_view program);

/// The --version flag's line in --help (in CLI11's words for --help).
inline constexpr const char* kVersionFlagHelp =
    "Print the version, the git revision and the libraries' versions, and exit";

}  // namespace imud::build_info
