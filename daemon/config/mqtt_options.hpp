#pragma once
// Settings of the MQTT publisher (`--mqtt mqtt://HOST:PORT[/PREFIX]`, `[mqtt]` in the config file),
// and the broker URI they start from. Kept apart from the publisher so the configuration does not
// pull in libmosquitto.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace imud::daemon {

inline constexpr std::uint16_t kDefaultMqttPort = 1883;
inline constexpr std::uint16_t kDefaultMqttTlsPort = 8883;
inline constexpr std::string_view kDefaultMqttPrefix = "imud";

/// What `mqtt://HOST[:PORT][/PREFIX]` (or `mqtts://…`, TLS) says.
struct MqttBroker {
  std::string host;
  std::uint16_t port = kDefaultMqttPort;
  std::string prefix{kDefaultMqttPrefix};  // one or more topic levels, no '+', '#', empty levels
  bool tls = false;                        // mqtts://
};

/// The broker, or why not ("expected mqtt://HOST[:PORT][/PREFIX]", …). Credentials are not taken
/// from the URI (they would show in `ps`): username and password go in the config file.
struct MqttBrokerParse {
  std::optional<MqttBroker> broker;
  std::string error;
};
MqttBrokerParse parse_mqtt_uri(std::string_view uri);

/// Empty when `prefix` is usable as the first topic levels, else what is wrong with it.
std::string mqtt_prefix_error(std::string_view prefix);

struct MqttOptions {
  MqttBroker broker;
  /// The topic level after the prefix. Empty: this machine's host name (sanitized like device names).
  std::string hostname;
  /// Empty: "imud-HOSTNAME-PID" (unique per daemon, so two daemons never take over each other's session).
  std::string client_id;
  int qos = 0;                       // of att and imu messages; status messages use at least 1
  double att_rate_hz = 0;            // maximum att messages per second per device; 0: every estimate
  bool imu = false;                  // also publish raw samples to …/imu
  double imu_rate_hz = 0;            // maximum imu messages per second per device; 0: every sample
  bool timing = false;               // add imud_t_in_ns (host steady time the sample entered the tracker)
  /// Reports waiting in imud's queue for the publisher thread, and separately messages handed to
  /// libmosquitto but not yet written (QoS 0) or acknowledged (QoS 1, 2). When imud's queue is
  /// full the oldest reports are dropped and counted; the reader threads never wait.
  std::size_t queue_limit = 4096;
  int keepalive_s = 30;
  double retry_initial_s = 0.5;      // reconnect backoff: doubling from this …
  double retry_max_s = 8.0;          // … up to this
  std::string username;              // empty: none
  std::string password;
  std::string ca_file;               // TLS: the CA certificates to trust (PEM); mqtts:// without it: /etc/ssl/certs
  std::string cert_file;             // TLS client certificate (PEM), with key_file
  std::string key_file;
};

}  // namespace imud::daemon
