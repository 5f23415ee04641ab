#pragma once
// The daemon as a whole: devices, recorder, server and signals wired onto one event loop.

#include "config.hpp"

namespace imud::daemon {

/// Runs until SIGINT or SIGTERM; returns the process exit code. Errors at start (a device that
/// cannot be opened, an address in use, a recording directory that exists) are logged and give 1.
int run_daemon(const DaemonConfig& config);

}  // namespace imud::daemon
