// The broker URI (--mqtt, mqtt.broker) and the topic names devices get.
#include "mqtt_options.hpp"
#include "mqtt_topics.hpp"

#include <gtest/gtest.h>

namespace imud::daemon {
namespace {

MqttBroker broker_of(const std::string& uri) {
  const auto parsed = parse_mqtt_uri(uri);
  EXPECT_TRUE(parsed.broker) << uri << ": " << parsed.error;
  return parsed.broker.value_or(MqttBroker{});
}

std::string error_of(const std::string& uri) {
  const auto parsed = parse_mqtt_uri(uri);
  EXPECT_FALSE(parsed.broker) << uri;
  return parsed.error;
}

TEST(MqttUri, HostPortAndPrefix) {
  const auto b = broker_of("mqtt://broker.lan:1884/site/lab");
  EXPECT_EQ(b.host, "broker.lan");
  EXPECT_EQ(b.port, 1884);
  EXPECT_EQ(b.prefix, "site/lab");
  EXPECT_FALSE(b.tls);
}

TEST(MqttUri, DefaultsArePort1883AndPrefixImud) {
  for (const std::string uri : {"mqtt://127.0.0.1", "mqtt://127.0.0.1/", "mqtt://127.0.0.1:1883"}) {
    const auto b = broker_of(uri);
    EXPECT_EQ(b.host, "127.0.0.1") << uri;
    EXPECT_EQ(b.port, kDefaultMqttPort) << uri;
    EXPECT_EQ(b.prefix, "imud") << uri;
  }
}

TEST(MqttUri, MqttsIsTlsOn8883) {
  const auto b = broker_of("mqtts://broker.example.com");
  EXPECT_TRUE(b.tls);
  EXPECT_EQ(b.port, kDefaultMqttTlsPort);
}

TEST(MqttUri, Ipv6InBrackets) {
  const auto b = broker_of("mqtt://[::1]:2000/x");
  EXPECT_EQ(b.host, "::1");
  EXPECT_EQ(b.port, 2000);
  EXPECT_EQ(broker_of("mqtt://[fe80::1]").port, kDefaultMqttPort);
}

TEST(MqttUri, MistakesSayWhat) {
  EXPECT_EQ(error_of("tcp://host:1883"), "expected mqtt://HOST[:PORT][/PREFIX] or mqtts://…");
  EXPECT_EQ(error_of("127.0.0.1:1883"), "expected mqtt://HOST[:PORT][/PREFIX] or mqtts://…");
  EXPECT_EQ(error_of("mqtt://:1883").substr(0, 27), "the broker's host is missin");
  EXPECT_EQ(error_of("mqtt://host:"), "the port is empty");
  EXPECT_EQ(error_of("mqtt://host:0"), "the port must be a number in 1..65535");
  EXPECT_EQ(error_of("mqtt://host:65536"), "the port must be a number in 1..65535");
  EXPECT_EQ(error_of("mqtt://host:12ab"), "the port must be a number in 1..65535");
  EXPECT_EQ(error_of("mqtt://[::1"), "expected mqtt://HOST[:PORT][/PREFIX] or mqtts://…");
  EXPECT_NE(error_of("mqtt://user:secret@host").find("mqtt.username"), std::string::npos);
}

TEST(MqttUri, PrefixesThatWouldMisroute) {
  EXPECT_EQ(error_of("mqtt://h/a/+/b"), "the topic prefix must not contain the wildcards '+' or '#'");
  EXPECT_EQ(error_of("mqtt://h/#"), "the topic prefix must not contain the wildcards '+' or '#'");
  EXPECT_EQ(error_of("mqtt://h/a//b"), "the topic prefix has an empty level ('//', or '/' at an end)");
  EXPECT_EQ(error_of("mqtt://h/a/"), "the topic prefix has an empty level ('//', or '/' at an end)");
  EXPECT_EQ(error_of("mqtt://h/$SYS"), "a topic prefix must not start with '$' (reserved for the broker)");
  EXPECT_EQ(error_of("mqtt://h/a\tb"), "the topic prefix must not contain control characters");
  EXPECT_EQ(mqtt_prefix_error("imud"), "");
  EXPECT_EQ(mqtt_prefix_error("a/b/c-d_e.f:g"), "");
}

TEST(MqttTopics, DeviceNamesBecomeOneSafeLevel) {
  EXPECT_EQ(mqtt_topic_level("sim:turntable"), "sim_turntable");
  EXPECT_EQ(mqtt_topic_level("serial:/dev/ttyUSB0?baud=115200"), "serial__dev_ttyUSB0_baud_115200");
  EXPECT_EQ(mqtt_topic_level("a+b#c d"), "a_b_c_d");
  EXPECT_EQ(mqtt_topic_level("desk-1.left_arm"), "desk-1.left_arm");
  EXPECT_EQ(mqtt_topic_level(""), "device");
  EXPECT_EQ(mqtt_topic_level(".."), "device");
}

TEST(MqttTopics, LevelsStayUniqueAfterSanitizing) {
  EXPECT_EQ(mqtt_device_levels({"sim:a", "sim_a", "sim:a#2", "sim_a_2"}),
            (std::vector<std::string>{"sim_a", "sim_a_2", "sim_a_2_2", "sim_a_2_3"}));
}

TEST(MqttTopics, Layout) {
  const auto t = mqtt_device_topics("site/imud", "rig3", "sim_turntable");
  EXPECT_EQ(t.att, "site/imud/rig3/sim_turntable/att");
  EXPECT_EQ(t.imu, "site/imud/rig3/sim_turntable/imu");
  EXPECT_EQ(t.status, "site/imud/rig3/sim_turntable/status");
  EXPECT_EQ(mqtt_daemon_status_topic("site/imud", "rig3"), "site/imud/rig3/status");
}

}  // namespace
}  // namespace imud::daemon
