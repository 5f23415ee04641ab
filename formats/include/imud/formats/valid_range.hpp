#pragma once
// The valid range of a numeric setting, and the one check every reader of settings uses (the
// configuration file, device URI options, imuctl's options, scenario files, recorded files), so
// that a value out of range is refused where it is read, with the same message everywhere:
//   "KEY = VALUE is outside its valid range [MIN, MAX]"
// Ranges are closed unless marked open at the low end ("(0, 1e6]": a positive number). NaN is never
// in range; infinities only where a bound is infinite.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace imud::formats {

struct ValidRange {
  double min = 0;
  double max = 0;
  bool min_open = false;  // true: min itself is not valid

  bool contains(double value) const { return (min_open ? value > min : value >= min) && value <= max; }
  /// "[0, 1000]" or "(0, 1e+06]".
  std::string text() const;
};

/// [min, max].
constexpr ValidRange closed(double min, double max) { return {min, max, false}; }
/// (min, max]: e.g. a rate or a period that must be positive.
constexpr ValidRange above(double min, double max) { return {min, max, true}; }

/// Empty when `value` is in `range`; otherwise the message above.
std::optional<std::string> range_error(std::string_view key, double value, const ValidRange& range);
/// The same for integer settings (the value printed exactly).
std::optional<std::string> range_error(std::string_view key, std::int64_t value, const ValidRange& range);

/// Timestamps read from files are within ±2^62 ns (±146 years around their epoch): the difference of
/// two, or one plus an offset to Unix time (< 2^62 ns until 2116), then cannot overflow int64.
inline constexpr ValidRange kTimestampNsRange = closed(-4611686018427387904.0, 4611686018427387904.0);

}  // namespace imud::formats
