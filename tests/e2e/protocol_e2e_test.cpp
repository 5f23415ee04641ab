// The real imud binary over real sockets: the gpsd exchange, several devices, rate limits, a
// client that never reads, a broken config.

#include "imud_process.hpp"

#include <gtest/gtest.h>

#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

namespace imud::e2e {
namespace {

TEST(ImudE2e, GpsdExchange) {
  Running r("exchange", {"--device", "replay:@DIR@/motion.csv?loop=1"});
  ASSERT_NE(r.port, 0) << r.imud->log();
  Client c(r.port);

  c.send("?WATCH={\"enable\":true,\"json\":true};");
  const json devices = c.next();
  ASSERT_EQ(devices.value("class", ""), "DEVICES") << devices.dump();
  ASSERT_EQ(devices["devices"].size(), 1u);
  const std::string path = devices["devices"][0]["path"];
  EXPECT_EQ(devices["devices"][0]["driver"], "replay");
  const json watch = c.next();
  EXPECT_EQ(watch.value("class", ""), "WATCH");
  EXPECT_EQ(watch["enable"], true);
  EXPECT_EQ(watch["json"], true);

  const json att = c.next_of("ATT");
  EXPECT_EQ(att["device"], path);
  for (const char* key : {"time", "heading", "pitch", "roll", "yaw", "gyro_x", "gyro_y", "gyro_z", "acc_x", "acc_y",
                          "acc_z", "mag_x", "mag_y", "mag_z", "q_world_body", "imud_gyro_bias", "imud_status",
                          "imud_flags", "imud_t_ns"})
    EXPECT_TRUE(att.contains(key)) << key << " missing in " << att.dump();
  EXPECT_EQ(att["q_world_body"].size(), 4u);

  c.send("?POLL;\n");
  const json poll = c.next_of("POLL");
  EXPECT_EQ(poll["active"], 1);
  ASSERT_EQ(poll["att"].size(), 1u);
  EXPECT_EQ(poll["att"][0]["class"], "ATT");

  // Junk gets an ERROR, and the connection keeps working.
  c.send("hello imud\n");
  const json error = c.next_of("ERROR");
  EXPECT_FALSE(error.value("message", "").empty());
  c.send("?FOO;");
  c.next_of("ERROR");
  c.send("?VERSION;");
  EXPECT_EQ(c.next_of("VERSION")["proto_major"], 3);
  c.send("?DEVICES;");
  EXPECT_EQ(c.next_of("DEVICES")["devices"].size(), 1u);

  // Stop: after the WATCH reply no ATT may follow.
  c.send("?WATCH={\"enable\":false}\n");
  json reply;
  do {
    reply = c.next();
  } while (reply.is_object() && reply.value("class", "") != "WATCH");
  EXPECT_EQ(reply["enable"], false);
  while (const auto line = c.tcp.read_line(300ms)) EXPECT_EQ(line->find("\"ATT\""), std::string::npos) << *line;

  // NMEA is not spoken: the client is told so, and nothing streams until it asks for JSON.
  c.send("?WATCH={\"enable\":true,\"json\":false,\"nmea\":true};");
  const json nmea_error = c.next_of("ERROR");
  EXPECT_NE(nmea_error.value("message", "").find("JSON only"), std::string::npos) << nmea_error.dump();
  while (const auto line = c.tcp.read_line(300ms)) EXPECT_EQ(line->find("\"ATT\""), std::string::npos) << *line;
  c.send("?WATCH={\"json\":true};");
  EXPECT_EQ(c.next_of("ATT")["device"], path);
}

TEST(ImudE2e, SeveralDevicesWithTheirOwnSettings) {
  Running r("several", {"--config", "@DIR@/imud.toml"},
            "[[device]]\nuri = \"replay:@DIR@/motion.csv?loop=1\"\nname = \"left\"\nfilter = \"gyro\"\n"
            "[[device]]\nuri = \"replay:@DIR@/motion.csv?loop=1&speed=2\"\nname = \"right\"\n"
            "axis_remap = \"y,-x,z\"\n");
  ASSERT_NE(r.port, 0) << r.imud->log();

  Client c(r.port);
  c.send("?WATCH={\"enable\":true,\"json\":true,\"rate\":50}");
  const json devices = c.next_of("DEVICES");
  ASSERT_EQ(devices["devices"].size(), 2u);
  EXPECT_EQ(devices["devices"][0]["path"], "left");
  EXPECT_EQ(devices["devices"][1]["path"], "right");
  bool seen_left = false, seen_right = false;
  for (int i = 0; i < 400 && !(seen_left && seen_right); ++i) {
    const json att = c.next_of("ATT");
    seen_left = seen_left || att["device"] == "left";
    seen_right = seen_right || att["device"] == "right";
  }
  EXPECT_TRUE(seen_left && seen_right);

  // "device" narrows the stream to one.
  c.send("?WATCH={\"device\":\"right\"}");
  json reply;
  do {
    reply = c.next();
  } while (reply.is_object() && reply.value("class", "") != "WATCH");
  EXPECT_EQ(reply["device"], "right");
  for (int i = 0; i < 50; ++i) EXPECT_EQ(c.next_of("ATT")["device"], "right");
}

TEST(ImudE2e, RateLimitAndRawImuAndNed) {
  Running r("rate", {"--device", "replay:@DIR@/motion.csv?loop=1&speed=max"});
  ASSERT_NE(r.port, 0) << r.imud->log();
  Client c(r.port);
  c.send("?WATCH={\"enable\":true,\"json\":true,\"rate\":10,\"imu\":true,\"frame\":\"NED\"};");
  EXPECT_EQ(c.next_of("WATCH")["rate"], 10.0);
  std::optional<std::int64_t> last_t;
  int atts = 0, imus = 0;
  while (atts < 40) {
    const json j = c.next();
    ASSERT_TRUE(j.is_object());
    const std::string cls = j.value("class", "");
    if (cls == "IMU") ++imus;
    if (cls != "ATT") continue;
    ++atts;
    EXPECT_EQ(j["imud_frame"], "NED");
    const std::int64_t t = j["imud_t_ns"];
    // At most 10 per second of sample time: consecutive reports at least 100 ms apart (one sample
    // period of slack for the 1 kHz grid).
    if (last_t) {
      EXPECT_GE(t - *last_t, 99'000'000) << "after " << atts << " reports";
    }
    last_t = t;
  }
  EXPECT_GE(imus, 39);
}

int connect_never_reading(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  const int small = 2048;
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  const std::string watch = "?WATCH={\"enable\":true,\"json\":true};";
  EXPECT_EQ(::send(fd, watch.data(), watch.size(), 0), static_cast<ssize_t>(watch.size()));
  return fd;
}

TEST(ImudE2e, ClientThatNeverReadsIsDroppedOthersKeepReceiving) {
  Running r("slow", {"--config", "@DIR@/imud.toml"},
            "[clients]\nqueue_limit = 256\nsend_buffer_bytes = 16384\n"
            "[[device]]\nuri = \"replay:@DIR@/motion.csv?loop=1\"\n");
  ASSERT_NE(r.port, 0) << r.imud->log();

  Client good(r.port);
  // 200 Hz leaves the reading client seconds of slack on a busy machine.
  good.send("?WATCH={\"enable\":true,\"json\":true,\"rate\":200}\n");
  good.next_of("ATT");
  const int slow = connect_never_reading(r.port);
  // The good client keeps reading all the while; the slow one is dropped once its buffers fill.
  bool dropped = false;
  int after_drop = 0;
  const auto deadline = std::chrono::steady_clock::now() + 120s;
  for (int i = 0; std::chrono::steady_clock::now() < deadline && after_drop < 400; ++i) {
    const json j = good.next_of("ATT");
    ASSERT_TRUE(j.is_object());
    if (!dropped && i % 20 == 0 && r.imud->log().find("dropped: not reading") != std::string::npos) dropped = true;
    if (dropped) ++after_drop;
  }
  EXPECT_TRUE(dropped) << r.imud->log();
  EXPECT_EQ(after_drop, 400);
  ::close(slow);
  r.imud->signal(SIGTERM);
  EXPECT_EQ(r.imud->wait_exit(), 0);
  EXPECT_NE(r.imud->log().find("1 dropped for not reading"), std::string::npos) << r.imud->log();
  r.imud.reset();
}

TEST(ImudE2e, BrokenConfigFailsAtStartWithFileAndLine) {
  ScratchDir dir("badcfg");
  const std::string cfg = dir.file("imud.toml");
  write_text(cfg, "log_level = \"info\"\n\n[[device]]\nuri = \"sim:turntable\"\nfilter = \"kalman\"\n");
  ImudProcess imud({"--config", cfg, "--listen", "127.0.0.1:0"}, dir.file("imud.log"));
  const auto code = imud.wait_exit();
  ASSERT_TRUE(code.has_value());
  EXPECT_NE(*code, 0);
  EXPECT_NE(imud.log().find(cfg + ":5:10: device[0].filter: unknown filter 'kalman'"), std::string::npos)
      << imud.log();

  write_text(cfg, "listen = [\"127.0.0.1:0\"\n");  // TOML syntax error on line 1
  ImudProcess imud2({"--config", cfg}, dir.file("imud2.log"));
  const auto code2 = imud2.wait_exit();
  ASSERT_TRUE(code2.has_value());
  EXPECT_NE(*code2, 0);
  EXPECT_NE(imud2.log().find(cfg + ":"), std::string::npos) << imud2.log();
}

TEST(ImudE2e, UnknownDeviceSchemeFailsAtStart) {
  ScratchDir dir("baddev");
  ImudProcess imud({"--device", "tcp:somewhere", "--listen", "127.0.0.1:0"}, dir.file("imud.log"));
  const auto code = imud.wait_exit();
  ASSERT_TRUE(code.has_value());
  EXPECT_NE(*code, 0);
  EXPECT_NE(imud.log().find("unknown scheme 'tcp'"), std::string::npos) << imud.log();
}

}  // namespace
}  // namespace imud::e2e
