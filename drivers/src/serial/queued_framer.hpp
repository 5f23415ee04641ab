#pragma once
// A framer that keeps the bytes it was fed in a ByteQueue until next_frame() finds a frame in them:
// what the fixed-frame and line framers share.

#include "imud/drivers/framer.hpp"

namespace imud::drivers {

class QueuedFramer : public Framer {
 public:
  void feed(std::span<const std::uint8_t> bytes) override { queue_.append(bytes); }
  void reset() override { queue_.clear(); }

 protected:
  ByteQueue queue_;
};

}  // namespace imud::drivers
