#pragma once
// Topic names of the MQTT publisher: PREFIX/HOSTNAME/DEVICE/{att,imu,status} per device, and
// PREFIX/HOSTNAME/status for the daemon itself (its last will). Pure: no broker, no clock.

#include <string>
#include <string_view>
#include <vector>

namespace imud::daemon {

/// One topic level for a name (a device path, a host name): letters, digits, '-', '_' and '.'
/// kept, everything else '_' (the rule of the recording directories), so '/', '+', '#', spaces
/// and control characters never reach a topic. "sim:turntable" → "sim_turntable".
std::string mqtt_topic_level(std::string_view name);

/// The topic level of each device, in device order: mqtt_topic_level of its path, made unique
/// where two paths sanitize to the same text ("sim:a" and "sim_a" → "sim_a", "sim_a_2").
std::vector<std::string> mqtt_device_levels(const std::vector<std::string>& device_paths);

struct MqttDeviceTopics {
  std::string att;     // estimates, ATT objects
  std::string imu;     // raw samples, IMU objects
  std::string status;  // retained DEVICE object: present ("activated") or gone
};

/// `prefix` and `hostname_level` as given (the prefix checked, the host name sanitized already).
MqttDeviceTopics mqtt_device_topics(std::string_view prefix, std::string_view hostname_level,
                                    std::string_view device_level);
/// The daemon's own presence: retained "online", and "offline" as the last will.
std::string mqtt_daemon_status_topic(std::string_view prefix, std::string_view hostname_level);

}  // namespace imud::daemon
