#include "serial/option_text.hpp"

#include <cmath>
#include <stdexcept>

namespace imud::drivers {

double positive_number(const DeviceUri& uri, const std::string& key, const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v) || v <= 0)
    throw std::invalid_argument("device '" + uri.text + "': " + key + "=" + text + " is not a positive number");
  return v;
}

unsigned small_integer(const DeviceUri& uri, const std::string& key, const std::string& text, unsigned max) {
  const double v = positive_number(uri, key, text);
  if (v != std::floor(v) || v > max)
    throw std::invalid_argument("device '" + uri.text + "': " + key + "=" + text + " is not an integer 1…" + std::to_string(max));
  return static_cast<unsigned>(v);
}

std::size_t one_of(const DeviceUri& uri, const std::string& key, const std::string& text,
                   std::initializer_list<std::string_view> choices) {
  std::size_t i = 0;
  std::string expected;
  for (const auto c : choices) {
    if (text == c) return i;
    expected += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + std::string(c);
    ++i;
  }
  throw std::invalid_argument("device '" + uri.text + "': " + key + "=" + text + " (expected " + expected + ")");
}

}  // namespace imud::drivers
