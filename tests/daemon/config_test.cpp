#include "config.hpp"
#include "config_error_of.hpp"

#include <gtest/gtest.h>

namespace imud::daemon {
namespace {

std::string error_of(const std::string& text) { return test::config_error_of(text); }

TEST(Config, FullExampleParses) {
  const auto c = parse_config(R"(
log_level = "debug"
listen = ["127.0.0.1:3000", "[::1]:3001"]
[record]
dir = "/tmp/rec"
[clients]
queue_limit = 64
send_buffer_bytes = 65536
[[device]]
uri = "replay:a.csv?speed=max"
name = "left"
filter = "gyro"
integrator = "exponential"
axis_remap = "x,-z,y"
initial_q_world_body = [1, 0, 0, 0]
gap_threshold_s = 0.2
[device.complementary]
accel_gain_per_s = 1.5
integral_gain_per_s2 = 0.01
[device.rest]
min_duration_s = 0.5
[[device]]
uri = "sim:default"
)", "imud.toml");
  EXPECT_EQ(c.log_level, "debug");
  ASSERT_EQ(c.server.listen.size(), 2u);
  EXPECT_EQ(c.server.listen[0].port, 3000);
  EXPECT_EQ(c.server.listen[1].host, "::1");
  EXPECT_EQ(c.record_dir, "/tmp/rec");
  EXPECT_EQ(c.server.client_queue_limit, 64u);
  EXPECT_EQ(c.server.client_send_buffer_bytes, 65536);
  ASSERT_EQ(c.devices.size(), 2u);
  EXPECT_EQ(c.devices[0].name, "left");
  EXPECT_EQ(c.devices[0].tracker.filter, "gyro");
  EXPECT_EQ(c.devices[0].tracker.integrator, fusion::IntegratorKind::exponential);
  EXPECT_EQ(c.devices[0].tracker.axis_remap.text(), "x,-z,y");
  EXPECT_DOUBLE_EQ(c.devices[0].tracker.gap_threshold_s.value_or(0.0), 0.2);
  EXPECT_DOUBLE_EQ(c.devices[0].tracker.complementary.accel_gain_per_s, 1.5);
  EXPECT_EQ(c.devices[0].tracker.complementary.integral_gain_per_s2, 0.01);
  EXPECT_DOUBLE_EQ(c.devices[0].tracker.rest.min_duration_s, 0.5);
  ASSERT_TRUE(c.devices[0].tracker.initial_q_world_body);
  EXPECT_EQ(c.devices[1].tracker.filter, "layered");
  EXPECT_EQ(device_paths(c.devices), (std::vector<std::string>{"left", "sim:default"}));
}

TEST(Config, EmptyFileGivesDefaults) {
  const auto c = parse_config("", "imud.toml");
  EXPECT_TRUE(c.devices.empty());
  ASSERT_EQ(c.server.listen.size(), 1u);
  EXPECT_EQ(c.server.listen[0].host, "127.0.0.1");
  EXPECT_EQ(c.server.listen[0].port, kDefaultPort);
}

TEST(Config, SyntaxErrorNamesFileLineAndColumn) {
  const std::string e = error_of("log_level = \"info\"\n[[device]\nuri = 1\n");
  EXPECT_EQ(e.rfind("imud.toml:2:", 0), 0u) << e;
}

TEST(Config, SemanticErrorsNameFileLineAndKey) {
  EXPECT_EQ(error_of("\n[[device]]\nuri = \"sim:x\"\nfilter = \"kalman\"\n"),
            "imud.toml:4:10: device[0].filter: unknown filter 'kalman' (known: layered, complementary, gyro)");
  EXPECT_NE(error_of("[[device]]\nuri = \"sim:x\"\naxis_remap = \"x,x,y\"\n").find("imud.toml:3:14: device[0].axis_remap"),
            std::string::npos);
  EXPECT_NE(error_of("listen = \"localhost\"\n").find("imud.toml:1:10: listen: expected HOST:PORT"), std::string::npos);
  EXPECT_NE(error_of("[[device]]\nname = \"a\"\n").find("device[0].uri: missing"), std::string::npos);
  EXPECT_NE(error_of("[[device]]\nuri = \"sim:x\"\nfliter = \"gyro\"\n").find("imud.toml:3:1: device[0].fliter: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of("[clients]\nqueue_limit = 0\n")
                .find("imud.toml:2:15: clients.queue_limit = 0 is outside its valid range [1, 16777216]"),
            std::string::npos);
  EXPECT_NE(error_of("log_level = \"loud\"\n").find("imud.toml:1:13: log_level"), std::string::npos);
  EXPECT_NE(error_of("[[device]]\nuri = \"sim:x\"\n[device.complementary]\naccel_gain_per_s = -1\n")
                .find("imud.toml:4:20: device[0].complementary.accel_gain_per_s = -1 is outside its valid range [0, 1000]"),
            std::string::npos);
}

TEST(Config, NumbersOutsideTheirRangeNameKeyValueAndRange) {
  EXPECT_EQ(error_of("[[device]]\nuri = \"sim:x\"\nstartup_s = 1e300\n"),
            "imud.toml:3:13: device[0].startup_s = 1e+300 is outside its valid range [0, 3600]");
  EXPECT_EQ(error_of("[[device]]\nuri = \"sim:x\"\ngyro_range_rad_s = 0\n"),
            "imud.toml:3:20: device[0].gyro_range_rad_s = 0 is outside its valid range (0, 1000]");
  EXPECT_EQ(error_of("[[device]]\nuri = \"sim:x\"\n[device.gyro_bias]\ntau_s = inf\n"),
            "imud.toml:4:9: device[0].gyro_bias.tau_s = inf is outside its valid range [0.001, 86400]");
  EXPECT_EQ(error_of("[mqtt]\nrate_hz = 1e12\n"), "imud.toml:2:11: mqtt.rate_hz = 1e+12 is outside its valid range [0, 10000]");
  EXPECT_EQ(error_of("[[device]]\nuri = \"sim:x\"\n[device.complementary]\nmag_dip_tolerance_rad = nan\n"),
            "imud.toml:4:25: device[0].complementary.mag_dip_tolerance_rad: expected a number in [0, 3.141592653589793]");
  // The edges are valid.
  const DaemonConfig c = parse_config("[[device]]\nuri = \"sim:x\"\nstartup_s = 3600\n[device.complementary]\n"
                                      "accel_gain_per_s = 1000\nstartup_gain_factor = 1\n", "imud.toml");
  EXPECT_EQ(c.devices[0].tracker.startup_s, 3600.0);
}

TEST(Config, EmptyRecordDirectoryIsRefused) {
  EXPECT_EQ(error_of("[record]\ndir = \"\"\n"),
            "imud.toml:2:7: record.dir: is empty; give the directory to record into (\".\" for the working directory)");
  EXPECT_EQ(parse_config("[record]\ndir = \".\"\n", "imud.toml").record_dir, ".");
}

TEST(Config, ClientLimitsAreReadAndChecked) {
  const DaemonConfig c = parse_config(
      "[clients]\nmax = 3\nmax_request_bytes = 100\nmax_bad_requests = 2\n[http]\nmax_browsers = 5\n", "imud.toml");
  EXPECT_EQ(c.server.max_clients, 3u);
  EXPECT_EQ(c.server.max_request_bytes, 100u);
  EXPECT_EQ(c.server.max_bad_requests, 2);
  ASSERT_TRUE(c.http);
  EXPECT_EQ(c.http->max_browsers, 5u);
  EXPECT_NE(error_of("[clients]\nmax = 0\n").find("imud.toml:2:7: clients.max = 0 is outside its valid range [1, 65536]"), std::string::npos);
  EXPECT_NE(error_of("[clients]\nmax_request_bytes = 8\n").find("clients.max_request_bytes = 8 is outside its valid range [64, 1048576]"),
            std::string::npos);
  EXPECT_NE(error_of("[http]\nmax_browsers = \"many\"\n").find("http.max_browsers: expected an integer"),
            std::string::npos);
}

TEST(Config, LatencyIsALayeredFilterSettingWithABound) {
  const DaemonConfig c = parse_config("[[device]]\nuri = \"sim:a\"\nlatency_s = 0.00175\n"
                                      "[[device]]\nuri = \"sim:b\"\nlatency_s = 0\n", "imud.toml");
  ASSERT_EQ(c.devices.size(), 2u);
  ASSERT_TRUE(c.devices[0].tracker.layered.output_lead_s);
  EXPECT_DOUBLE_EQ(*c.devices[0].tracker.layered.output_lead_s, 0.00175);
  EXPECT_FALSE(c.devices[1].tracker.layered.output_lead_s);  // 0: off
  EXPECT_NE(error_of("[[device]]\nuri = \"sim:x\"\nlatency_s = -0.001\n")
                .find("imud.toml:3:13: device[0].latency_s: must be >= 0"),
            std::string::npos);
  EXPECT_NE(error_of("[[device]]\nuri = \"sim:x\"\nlatency_s = 0.5\n").find("device[0].latency_s: must be at most"),
            std::string::npos);
  EXPECT_NE(error_of("[[device]]\nuri = \"sim:x\"\nlatency_s = 0.002\nfilter = \"gyro\"\n")
                .find("device[0].latency_s: is a setting of the layered filter, not of 'gyro'"),
            std::string::npos);
}

TEST(Config, MissingFileSaysSo) {
  try {
    load_config_file("/nonexistent/imud.toml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/imud.toml: cannot open: No such file or directory (the config file)");
  }
  try {
    load_config_file("/dev/zero");  // read without end before
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "/dev/zero: is a character device, not a regular file (the config file)");
  }
}

TEST(Config, DuplicatePathsAreMadeUnique) {
  std::vector<DeviceConfig> d(3);
  d[0].uri = d[1].uri = "sim:default";
  d[2].uri = "replay:x";
  EXPECT_EQ(device_paths(d), (std::vector<std::string>{"sim:default", "sim:default#2", "replay:x"}));
}

// Found by fuzz/config: "x", "x", "x#2" gave the second and third device the same path.
TEST(Config, PathsStayUniqueWhenANameLooksLikeAMadeUpOne) {
  std::vector<DeviceConfig> d(4);
  d[0].uri = d[1].uri = "sim:default";
  d[2].name = "sim:default#2";
  d[3].uri = "sim:default";
  EXPECT_EQ(device_paths(d),
            (std::vector<std::string>{"sim:default", "sim:default#2", "sim:default#2#2", "sim:default#3"}));
}

TEST(ListenAddress, Parses) {
  EXPECT_EQ(parse_listen_address("0.0.0.0:2948")->host, "0.0.0.0");
  EXPECT_EQ(parse_listen_address("[::1]:0")->port, 0);
  EXPECT_FALSE(parse_listen_address("localhost"));
  EXPECT_FALSE(parse_listen_address("::1:80"));
  EXPECT_FALSE(parse_listen_address("host:70000"));
  EXPECT_EQ(parse_listen_address("[::1]:5")->text(), "[::1]:5");
}

}  // namespace
}  // namespace imud::daemon
