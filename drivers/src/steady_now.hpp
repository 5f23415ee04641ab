#pragma once
// The host's steady clock as int64 ns: the receive time of a report or frame when the transport
// gives none.

#include <chrono>
#include <cstdint>

namespace imud::drivers {

inline std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace imud::drivers
