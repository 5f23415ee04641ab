#include "imud/drivers/tick_unwrapper.hpp"

#include <limits>
#include <stdexcept>

namespace imud::drivers {

namespace {
__extension__ typedef __int128 Int128;  // GCC/Clang; -Wpedantic-clean through __extension__

// Device time saturates at the ends of int64 instead of wrapping to the far past or future (and
// instead of signed overflow): only a garbage counter gets there, e.g. a 64-bit one that jumps by
// almost 2^63 ticks, and a frozen time is what the later stages drop.
std::int64_t saturate(Int128 v) {
  constexpr auto lo = std::numeric_limits<std::int64_t>::min();
  constexpr auto hi = std::numeric_limits<std::int64_t>::max();
  return static_cast<std::int64_t>(v < lo ? lo : (v > hi ? hi : v));
}
}  // namespace

TickUnwrapper::TickUnwrapper(unsigned counter_bits, TickPeriod period)
    : bits_(counter_bits), mask_(counter_bits >= 64 ? ~0ULL : ((1ULL << counter_bits) - 1)), period_(period) {
  if (counter_bits < 1 || counter_bits > 64) throw std::invalid_argument("TickUnwrapper: counter_bits must be 1…64");
  if (period.num_ns <= 0 || period.den <= 0) throw std::invalid_argument("TickUnwrapper: tick period must be > 0");
}

std::int64_t TickUnwrapper::unwrap_ns(std::uint64_t raw_ticks) {
  const std::uint64_t raw = raw_ticks & mask_;
  if (!started_) {
    started_ = true;
    total_ticks_ = saturate(raw);  // a 64-bit counter past 2^63 ticks is not a real clock
  } else {
    // Forward distance modulo 2^bits; more than half the range forward is really a step back.
    const std::uint64_t forward = (raw - last_raw_) & mask_;
    const std::uint64_t half = bits_ >= 64 ? (1ULL << 63) : (1ULL << (bits_ - 1));
    if (forward < half) {
      if (raw < last_raw_) ++wraps_;
      total_ticks_ = saturate(static_cast<Int128>(total_ticks_) + forward);
    } else {
      const std::uint64_t back = (last_raw_ - raw) & mask_;
      total_ticks_ = saturate(static_cast<Int128>(total_ticks_) - back);
    }
  }
  last_raw_ = raw;
  // 128-bit product: ticks × num can exceed int64 before the division.
  return saturate(static_cast<Int128>(total_ticks_) * period_.num_ns / period_.den);
}

}  // namespace imud::drivers
