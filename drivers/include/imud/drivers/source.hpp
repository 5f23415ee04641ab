#pragma once
// The one interface every device kind implements: the simulator, replayed files, serial and HID.
// A reader thread calls read() in a loop; the source does blocking I/O and decoding, nothing else.

#include "imud/fusion/imu_sample.hpp"

#include <chrono>
#include <string>

namespace imud::drivers {

enum class ReadStatus {
  sample,   // `sample` holds a new measurement
  timeout,  // nothing arrived within the timeout; call again
  end,      // the source is finished for good (end of a file that does not loop)
};

class Source {
 public:
  virtual ~Source() = default;
  /// Waits at most `timeout` for the next sample.
  virtual ReadStatus read(fusion::ImuSample& sample, std::chrono::milliseconds timeout) = 0;
  /// The URI it was opened from, as clients see it in DEVICE objects.
  virtual const std::string& uri() const = 0;
  /// Short driver name for DEVICE objects ("sim", "replay", "witmotion", …).
  virtual std::string driver() const = 0;
};

}  // namespace imud::drivers
