#include "imud/drivers/device_uri.hpp"

#include "imud/formats/number_text.hpp"

#include <stdexcept>

namespace imud::drivers {

std::optional<std::string> DeviceUri::param(const std::string& key) const {
  const auto it = params.find(key);
  if (it == params.end()) return std::nullopt;
  return it->second;
}

std::optional<double> DeviceUri::number(const std::string& key, const formats::ValidRange& range) const {
  const auto given = param(key);
  if (!given) return std::nullopt;
  const auto value = formats::parse_double(*given);
  if (!value)
    throw std::invalid_argument("device '" + text + "': " + key + "=" + *given + " is not a number (valid range " +
                                range.text() + ")");
  if (const auto error = formats::range_error(key, *value, range))
    throw std::invalid_argument("device '" + text + "': " + *error);
  return value;
}

std::optional<std::int64_t> DeviceUri::integer(const std::string& key, const formats::ValidRange& range) const {
  const auto given = param(key);
  if (!given) return std::nullopt;
  const auto value = formats::parse_int64(*given);
  if (!value)
    throw std::invalid_argument("device '" + text + "': " + key + "=" + *given +
                                " is not a whole number (valid range " + range.text() + ")");
  if (const auto error = formats::range_error(key, *value, range))
    throw std::invalid_argument("device '" + text + "': " + *error);
  return value;
}

DeviceUri parse_device_uri(std::string_view text) {
  DeviceUri uri;
  uri.text = std::string(text);
  const auto colon = text.find(':');
  if (colon == std::string_view::npos || colon == 0)
    throw std::invalid_argument("device '" + uri.text + "': expected SCHEME:PATH, e.g. sim:turntable");
  uri.scheme = std::string(text.substr(0, colon));
  std::string_view rest = text.substr(colon + 1);
  const auto question = rest.find('?');
  uri.path = std::string(rest.substr(0, question));
  if (uri.path.empty()) throw std::invalid_argument("device '" + uri.text + "': empty path after '" + uri.scheme + ":'");
  if (question != std::string_view::npos) {
    std::string_view query = rest.substr(question + 1);
    while (!query.empty()) {
      const auto amp = query.find('&');
      const std::string_view pair = query.substr(0, amp);
      const auto eq = pair.find('=');
      if (eq == std::string_view::npos || eq == 0)
        throw std::invalid_argument("device '" + uri.text + "': parameter '" + std::string(pair) +
                                    "' is not KEY=VALUE");
      uri.params[std::string(pair.substr(0, eq))] = std::string(pair.substr(eq + 1));
      if (amp == std::string_view::npos) break;
      query.remove_prefix(amp + 1);
    }
  }
  return uri;
}

}  // namespace imud::drivers
