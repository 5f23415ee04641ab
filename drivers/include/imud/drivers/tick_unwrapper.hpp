#pragma once
// The one function that turns a device's wrapping tick counter into int64 nanoseconds. Every
// protocol with a device clock goes through it, so wrap handling is written (and tested) once.
//
// A counter of `counter_bits` bits (1…64) that ticks every num/den ns. Consecutive readings are
// taken to be less than half the counter's range apart: a smaller reading is a wrap, unless it is
// within half the range behind, when it is a step back (reported as such, never hidden).

#include <cstdint>

namespace imud::drivers {

struct TickPeriod {
  std::int64_t num_ns = 1;  // one tick lasts num_ns / den ns (16/3 µs: num 16000, den 3)
  std::int64_t den = 1;
};

class TickUnwrapper {
 public:
  /// Throws std::invalid_argument for counter_bits outside 1…64 or a non-positive period.
  TickUnwrapper(unsigned counter_bits, TickPeriod period);

  /// Device time of `raw_ticks` (only its low counter_bits bits are used) in ns; the first reading
  /// maps to raw_ticks × period, later ones follow it across wraps.
  std::int64_t unwrap_ns(std::uint64_t raw_ticks);

  /// Forget the history (the device restarted).
  void reset() { started_ = false; }
  /// Wraps seen so far.
  std::int64_t wraps() const { return wraps_; }

 private:
  unsigned bits_;
  std::uint64_t mask_;
  TickPeriod period_;
  bool started_ = false;
  std::uint64_t last_raw_ = 0;
  std::int64_t total_ticks_ = 0;
  std::int64_t wraps_ = 0;
};

}  // namespace imud::drivers
