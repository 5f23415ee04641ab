#include "mqtt_topics.hpp"

#include "recorder.hpp"

#include <set>

namespace imud::daemon {

std::string mqtt_topic_level(std::string_view name) { return recording_dir_name(std::string(name)); }

std::vector<std::string> mqtt_device_levels(const std::vector<std::string>& device_paths) {
  std::vector<std::string> levels;
  std::set<std::string> taken;
  for (const auto& path : device_paths) {
    const std::string base = mqtt_topic_level(path);
    std::string level = base;
    for (int n = 2; taken.contains(level); ++n) level = base + "_" + std::to_string(n);
    taken.insert(level);
    levels.push_back(level);
  }
  return levels;
}

MqttDeviceTopics mqtt_device_topics(std::string_view prefix, std::string_view hostname_level,
                                    std::string_view device_level) {
  std::string base;
  base.append(prefix).append("/").append(hostname_level).append("/").append(device_level).append("/");
  return {base + "att", base + "imu", base + "status"};
}

std::string mqtt_daemon_status_topic(std::string_view prefix, std::string_view hostname_level) {
  std::string t;
  t.append(prefix).append("/").append(hostname_level).append("/status");
  return t;
}

}  // namespace imud::daemon
