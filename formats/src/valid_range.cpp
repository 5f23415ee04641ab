#include "imud/formats/valid_range.hpp"

#include "imud/formats/number_text.hpp"

namespace imud::formats {

namespace {
std::string number(double v) {
  std::string out;
  append_double(out, v);
  return out;
}

std::string outside(std::string_view key, const std::string& value, const ValidRange& range) {
  return std::string(key) + " = " + value + " is outside its valid range " + range.text();
}
}  // namespace

std::string ValidRange::text() const {
  return (min_open ? "(" : "[") + number(min) + ", " + number(max) + "]";
}

std::optional<std::string> range_error(std::string_view key, double value, const ValidRange& range) {
  if (range.contains(value)) return std::nullopt;
  return outside(key, number(value), range);
}

std::optional<std::string> range_error(std::string_view key, std::int64_t value, const ValidRange& range) {
  // Compared as double: exact for the bounds used (integers below 2^53, or powers of two).
  if (range.contains(static_cast<double>(value))) return std::nullopt;
  std::string text;
  append_int64(text, value);
  return outside(key, text, range);
}

}  // namespace imud::formats
