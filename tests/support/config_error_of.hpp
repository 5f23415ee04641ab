#pragma once
// The message a configuration text fails with, for the config tests of every suite.
#include "config.hpp"

#include <string>

namespace imud::daemon::test {

/// What parse_config says about `text` (as the file imud.toml), or "(no error)".
inline std::string config_error_of(const std::string& text) {
  try {
    parse_config(text, "imud.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace imud::daemon::test
