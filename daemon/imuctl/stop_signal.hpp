#pragma once
// Ctrl-C (SIGINT) and SIGTERM end imuctl's streaming commands cleanly: the handler only sets a
// flag, the command's loop checks it and finishes what it was writing. A closed pipe (`| head`)
// is an error from write(), not a signal that kills the process.

namespace imud::imuctl {

void install_stop_signals();
bool stop_requested();

}  // namespace imud::imuctl
