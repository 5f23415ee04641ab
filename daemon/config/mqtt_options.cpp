#include "mqtt_options.hpp"

#include <charconv>

namespace imud::daemon {

namespace {

constexpr std::string_view kUriForm = "expected mqtt://HOST[:PORT][/PREFIX] or mqtts://…";

}  // namespace

std::string mqtt_prefix_error(std::string_view prefix) {
  if (prefix.empty()) return "the topic prefix is empty";
  if (prefix.front() == '$') return "a topic prefix must not start with '$' (reserved for the broker)";
  std::size_t level_start = 0;
  for (std::size_t i = 0; i <= prefix.size(); ++i) {
    if (i == prefix.size() || prefix[i] == '/') {
      if (i == level_start) return "the topic prefix has an empty level ('//', or '/' at an end)";
      level_start = i + 1;
      continue;
    }
    const auto c = static_cast<unsigned char>(prefix[i]);
    if (c == '+' || c == '#') return "the topic prefix must not contain the wildcards '+' or '#'";
    if (c < 0x20 || c == 0x7f) return "the topic prefix must not contain control characters";
  }
  return {};
}

MqttBrokerParse parse_mqtt_uri(std::string_view uri) {
  MqttBroker b;
  std::string_view rest;
  if (uri.starts_with("mqtt://")) {
    rest = uri.substr(7);
  } else if (uri.starts_with("mqtts://")) {
    rest = uri.substr(8);
    b.tls = true;
    b.port = kDefaultMqttTlsPort;
  } else {
    return {std::nullopt, std::string(kUriForm)};
  }
  const auto slash = rest.find('/');
  std::string_view authority = rest.substr(0, slash);
  if (slash != std::string_view::npos && slash + 1 < rest.size()) {
    b.prefix = std::string(rest.substr(slash + 1));
    if (const auto e = mqtt_prefix_error(b.prefix); !e.empty()) return {std::nullopt, e};
  }
  if (authority.find('@') != std::string_view::npos)
    return {std::nullopt, "no credentials in the URI (they would show in the process list): set mqtt.username "
                          "and mqtt.password in the config file"};
  std::string_view port_text;
  if (authority.starts_with('[')) {  // [IPv6]:PORT
    const auto close = authority.find(']');
    if (close == std::string_view::npos) return {std::nullopt, std::string(kUriForm)};
    b.host = std::string(authority.substr(1, close - 1));
    const auto after = authority.substr(close + 1);
    if (!after.empty()) {
      if (after.front() != ':') return {std::nullopt, std::string(kUriForm)};
      port_text = after.substr(1);
      if (port_text.empty()) return {std::nullopt, "the port is empty"};
    }
  } else {
    const auto colon = authority.rfind(':');
    b.host = std::string(authority.substr(0, colon));
    if (colon != std::string_view::npos) {
      port_text = authority.substr(colon + 1);
      if (port_text.empty()) return {std::nullopt, "the port is empty"};
    }
  }
  if (b.host.empty()) return {std::nullopt, "the broker's host is missing (" + std::string(kUriForm) + ")"};
  if (!port_text.empty()) {
    unsigned port = 0;
    const auto r = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
    if (r.ec != std::errc() || r.ptr != port_text.data() + port_text.size() || port < 1 || port > 65535)
      return {std::nullopt, "the port must be a number in 1..65535"};
    b.port = static_cast<std::uint16_t>(port);
  }
  return {b, {}};
}

}  // namespace imud::daemon
