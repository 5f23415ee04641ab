// The [mqtt] section of the configuration file.
#include "config.hpp"
#include "config_error_of.hpp"

#include <gtest/gtest.h>

namespace imud::daemon {
namespace {

std::string error_of(const std::string& text) { return test::config_error_of(text); }

TEST(MqttConfig, OffUnlessAskedFor) { EXPECT_FALSE(parse_config("", "imud.toml").mqtt); }

TEST(MqttConfig, AnEmptySectionPublishesToTheLocalBroker) {
  const auto c = parse_config("[mqtt]\n", "imud.toml");
  ASSERT_TRUE(c.mqtt);
  EXPECT_EQ(c.mqtt->broker.host, "127.0.0.1");
  EXPECT_EQ(c.mqtt->broker.port, kDefaultMqttPort);
  EXPECT_EQ(c.mqtt->broker.prefix, "imud");
  EXPECT_EQ(c.mqtt->qos, 0);
  EXPECT_EQ(c.mqtt->att_rate_hz, 0);
  EXPECT_FALSE(c.mqtt->imu);
  EXPECT_TRUE(c.mqtt->hostname.empty());
}

TEST(MqttConfig, AllKeys) {
  const auto c = parse_config(R"(
[mqtt]
broker = "mqtts://broker.lan:8884/fleet"
hostname = "rig-3"
client_id = "imud-rig-3"
qos = 1
rate_hz = 50
imu = true
imu_rate_hz = 100.5
timing = true
queue_limit = 256
keepalive_s = 10
retry_initial_s = 0.25
retry_max_s = 30
username = "imud"
password = "secret"
ca_file = "/etc/imud/ca.pem"
cert_file = "/etc/imud/client.pem"
key_file = "/etc/imud/client.key"
)",
                              "imud.toml");
  ASSERT_TRUE(c.mqtt);
  const auto& m = *c.mqtt;
  EXPECT_EQ(m.broker.host, "broker.lan");
  EXPECT_EQ(m.broker.port, 8884);
  EXPECT_EQ(m.broker.prefix, "fleet");
  EXPECT_TRUE(m.broker.tls);
  EXPECT_EQ(m.hostname, "rig-3");
  EXPECT_EQ(m.client_id, "imud-rig-3");
  EXPECT_EQ(m.qos, 1);
  EXPECT_EQ(m.att_rate_hz, 50);
  EXPECT_TRUE(m.imu);
  EXPECT_EQ(m.imu_rate_hz, 100.5);
  EXPECT_TRUE(m.timing);
  EXPECT_EQ(m.queue_limit, 256u);
  EXPECT_EQ(m.keepalive_s, 10);
  EXPECT_EQ(m.retry_initial_s, 0.25);
  EXPECT_EQ(m.retry_max_s, 30);
  EXPECT_EQ(m.username, "imud");
  EXPECT_EQ(m.password, "secret");
  EXPECT_EQ(m.ca_file, "/etc/imud/ca.pem");
  EXPECT_EQ(m.cert_file, "/etc/imud/client.pem");
  EXPECT_EQ(m.key_file, "/etc/imud/client.key");
}

TEST(MqttConfig, MistakesNameTheKey) {
  EXPECT_EQ(error_of("[mqtt]\nbroker = \"tcp://h\"\n"),
            "imud.toml:2:10: mqtt.broker: expected mqtt://HOST[:PORT][/PREFIX] or mqtts://…");
  EXPECT_EQ(error_of("[mqtt]\nbroker = \"mqtt://h/a/#\"\n"),
            "imud.toml:2:10: mqtt.broker: the topic prefix must not contain the wildcards '+' or '#'");
  EXPECT_EQ(error_of("[mqtt]\nqos = 3\n"), "imud.toml:2:7: mqtt.qos = 3 is outside its valid range [0, 2]");
  EXPECT_EQ(error_of("[mqtt]\nrate_hz = -1\n"), "imud.toml:2:11: mqtt.rate_hz = -1 is outside its valid range [0, 10000]");
  EXPECT_EQ(error_of("[mqtt]\nimu = 1\n"), "imud.toml:2:7: mqtt.imu: expected true or false");
  EXPECT_EQ(error_of("[mqtt]\nqueue_limit = 0\n"), "imud.toml:2:15: mqtt.queue_limit = 0 is outside its valid range [1, 1048576]");
  EXPECT_EQ(error_of("[mqtt]\nkeepalive_s = 2\n"), "imud.toml:2:15: mqtt.keepalive_s = 2 is outside its valid range [5, 65535]");
  EXPECT_EQ(error_of("[mqtt]\nretry_initial_s = 10\n"),
            "imud.toml:2:19: mqtt.retry_initial_s: mqtt.retry_max_s must be >= mqtt.retry_initial_s");
  EXPECT_EQ(error_of("[mqtt]\ncert_file = \"c.pem\"\n"),
            "imud.toml:2:13: mqtt.cert_file: a client certificate needs both cert_file and key_file");
  EXPECT_EQ(error_of("[mqtt]\npassword = \"x\"\n"), "imud.toml:2:12: mqtt.password: needs mqtt.username");
  EXPECT_EQ(error_of("[mqtt]\nport = 1883\n").substr(0, 26), "imud.toml:2:1: mqtt.port: ");
  EXPECT_EQ(error_of("mqtt = \"mqtt://h\"\n"), "imud.toml:1:8: mqtt: expected a table");
}

}  // namespace
}  // namespace imud::daemon
