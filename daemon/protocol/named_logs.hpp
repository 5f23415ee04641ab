#pragma once
// The loggers that several of the daemon's files write to, each found once: imud's main() registers
// them (imud/main.cpp) before anything logs; a program that registers none gets spdlog's default
// logger. Inline, so every file shares the one lookup.

#include <spdlog/spdlog.h>

#include <memory>

namespace imud::daemon {

inline std::shared_ptr<spdlog::logger> daemon_log() {
  static auto l = spdlog::get("daemon") ? spdlog::get("daemon") : spdlog::default_logger();
  return l;
}

inline std::shared_ptr<spdlog::logger> web_log() {
  static auto l = spdlog::get("web") ? spdlog::get("web") : spdlog::default_logger();
  return l;
}

}  // namespace imud::daemon
