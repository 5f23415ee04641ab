// Devices and the daemon coming and going: a replay that reaches its end is announced as gone while
// the other devices keep streaming; imud killed with SIGKILL while recording leaves a recording that
// replays up to the cut.

#include "imud_process.hpp"

#include <gtest/gtest.h>

#include <signal.h>

#include <sstream>

namespace imud::e2e {
namespace {

namespace fs = std::filesystem;

TEST(ImudLifecycleE2e, ReplayReachingItsEndIsAnnouncedGoneOthersKeepStreaming) {
  ScratchDir dir("device_gone");
  // 8 s at real time: long enough to connect and watch on a busy machine before it ends.
  write_motion_csv(dir.file("short.csv"), 8000, 1000.0);
  write_motion_csv(dir.file("loop.csv"), 2000, 1000.0);
  write_text(dir.file("imud.toml"), "[[device]]\nuri = \"replay:" + dir.file("short.csv") +
                                        "\"\nname = \"short\"\n"
                                        "[[device]]\nuri = \"replay:" +
                                        dir.file("loop.csv") + "?loop=1\"\nname = \"looping\"\n");
  ImudProcess imud({"--config", dir.file("imud.toml"), "--listen", "127.0.0.1:0"}, dir.file("imud.log"));
  const auto port = imud.wait_for_port();
  ASSERT_NE(port, 0) << imud.log();

  Client c(port);
  c.send("?WATCH={\"enable\":true,\"json\":true,\"rate\":100};");
  const json devices = c.next_of("DEVICES");
  ASSERT_EQ(devices["devices"].size(), 2u) << devices.dump();
  if (!devices["devices"][0]["activated"].is_string())
    GTEST_SKIP() << "the 8 s replay ended before the client could watch (machine too busy)";

  // The stream until "short" is announced gone: ATT from both, then DEVICE with activated 0.
  json gone;
  int short_atts = 0;
  const auto deadline = std::chrono::steady_clock::now() + 120s;
  while (std::chrono::steady_clock::now() < deadline) {
    const json j = c.next(60s);
    ASSERT_TRUE(j.is_object());
    const std::string cls = j.value("class", "");
    if (cls == "ATT" && j["device"] == "short") ++short_atts;
    if (cls == "DEVICE" && j.value("path", "") == "short") {
      gone = j;
      break;
    }
  }
  ASSERT_TRUE(gone.is_object()) << "no DEVICE object for the finished replay\n" << imud.log();
  EXPECT_EQ(gone["activated"], 0) << gone.dump();
  EXPECT_EQ(gone["driver"], "replay");
  EXPECT_GT(short_atts, 0);

  // After it: the looping device goes on, the finished one says nothing more.
  for (int i = 0; i < 100; ++i) {
    const json att = c.next_of("ATT");
    ASSERT_TRUE(att.is_object());
    EXPECT_EQ(att["device"], "looping");
  }
  c.send("?DEVICES;");
  const json now = c.next_of("DEVICES");
  ASSERT_EQ(now["devices"].size(), 2u);
  EXPECT_EQ(now["devices"][0]["activated"], 0) << now.dump();
  EXPECT_TRUE(now["devices"][1]["activated"].is_string()) << now.dump();
  c.send("?POLL;");
  const json poll = c.next_of("POLL");
  EXPECT_EQ(poll["active"], 1) << poll.dump();
  ASSERT_EQ(poll["att"].size(), 1u) << poll.dump();
  EXPECT_EQ(poll["att"][0]["device"], "looping");

  imud.signal(SIGTERM);
  EXPECT_EQ(imud.wait_exit(), 0) << imud.log();
}

TEST(ImudLifecycleE2e, DeviceMissingAtStartIsRetriedAndAnnouncedWhenItAppears) {
  ScratchDir dir("late_device");
  const std::string late = dir.file("late.csv");
  write_text(dir.file("imud.toml"),
             "[[device]]\nuri = \"sim:turntable\"\nname = \"sim\"\n"
             "[[device]]\nuri = \"replay:" +
                 late + "?loop=1\"\nname = \"late\"\n");
  ImudProcess imud({"--config", dir.file("imud.toml"), "--listen", "127.0.0.1:0"}, dir.file("imud.log"));
  const auto port = imud.wait_for_port();
  ASSERT_NE(port, 0) << imud.log();
  ASSERT_TRUE(imud.wait_for_log("late: cannot open")) << imud.log();

  Client c(port);
  c.send("?WATCH={\"enable\":true,\"json\":true,\"rate\":50};");
  const json devices = c.next_of("DEVICES");
  ASSERT_EQ(devices["devices"].size(), 2u);
  EXPECT_EQ(devices["devices"][1]["activated"], 0) << devices.dump();
  EXPECT_EQ(c.next_of("ATT")["device"], "sim");  // the other device streams meanwhile

  // The file appears (renamed into place, so it is never seen half written).
  write_motion_csv(dir.file("late.tmp"), 2000, 1000.0);
  std::filesystem::rename(dir.file("late.tmp"), late);
  json appeared;
  const auto deadline = std::chrono::steady_clock::now() + 120s;
  while (std::chrono::steady_clock::now() < deadline && !appeared.is_object()) {
    const json j = c.next(60s);
    ASSERT_TRUE(j.is_object());
    if (j.value("class", "") == "DEVICE" && j.value("path", "") == "late") appeared = j;
  }
  ASSERT_TRUE(appeared.is_object()) << imud.log();
  EXPECT_TRUE(appeared["activated"].is_string()) << appeared.dump();
  bool late_att = false;
  for (int i = 0; i < 1000 && !late_att; ++i) late_att = c.next_of("ATT")["device"] == "late";
  EXPECT_TRUE(late_att);
  const std::string log = imud.log();
  EXPECT_NE(log.find("late: opened after"), std::string::npos) << log;
  // One error for the one reason, however many attempts.
  std::size_t errors = 0;
  for (auto at = log.find("late: cannot open"); at != std::string::npos;
       at = log.find("late: cannot open", at + 1))
    ++errors;
  EXPECT_EQ(errors, 1u) << log;
  imud.signal(SIGTERM);
  EXPECT_EQ(imud.wait_exit(), 0) << imud.log();
}

/// The data lines of a file a crash may have cut: without a last line that has no newline.
std::vector<std::string> complete_lines(const std::string& path) {
  const std::string text = read_text(path);
  std::vector<std::string> out;
  std::istringstream in(text.substr(0, text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1));
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') out.push_back(line);
  return out;
}

std::int64_t first_field_ns(const std::string& csv_line) {
  return std::stoll(csv_line.substr(0, csv_line.find(',')));
}

TEST(ImudLifecycleE2e, KilledWhileRecordingReplaysUpToTheCut) {
  ScratchDir dir("crash");
  const std::string rec = dir.file("rec");
  std::int64_t last_seen_t_ns = 0;
  {
    ImudProcess imud({"--device", "sim:turntable", "--record", rec, "--listen", "127.0.0.1:0"},
                     dir.file("live.log"));
    const auto port = imud.wait_for_port();
    ASSERT_NE(port, 0) << imud.log();
    Client c(port);
    c.send("?WATCH={\"enable\":true,\"json\":true};");
    for (int i = 0; i < 2500; ++i) {
      const json att = c.next_of("ATT");
      ASSERT_TRUE(att.is_object());
      last_seen_t_ns = att["imud_t_ns"];
    }
    imud.signal(SIGKILL);
    EXPECT_EQ(imud.wait_exit(), std::nullopt);  // died of the signal
  }
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(rec))
    if (e.is_directory()) dirs.push_back(e.path());
  ASSERT_EQ(dirs.size(), 1u);
  const std::string csv = (dirs[0] / "imu.csv").string();
  const auto live_samples = complete_lines(csv);
  const auto live_estimates = complete_lines((dirs[0] / "estimate.tum").string());
  ASSERT_GT(live_samples.size(), 100u);
  ASSERT_GT(live_estimates.size(), 100u);
  // Flushed twice a second: what a client had seen is on disk up to well under a second before.
  // (2 s of sample time of slack for a machine that delays the flush timer.)
  const std::int64_t recorded_until_ns = first_field_ns(live_samples.back());
  EXPECT_GE(recorded_until_ns, last_seen_t_ns - 2'000'000'000)
      << "recording ends " << (last_seen_t_ns - recorded_until_ns) / 1'000'000
      << " ms before the last ATT seen";

  // The cut recording replays: every complete sample, and the same estimates as far as both go.
  ImudProcess replay(
      {"--device", "replay:" + csv + "?speed=max", "--record", dir.file("again"), "--listen", "127.0.0.1:0"},
      dir.file("replay.log"));
  ASSERT_TRUE(replay.wait_for_log("end of data", 120s)) << replay.log();
  replay.signal(SIGTERM);
  ASSERT_EQ(replay.wait_exit(), 0) << replay.log();
  std::vector<fs::path> again;
  for (const auto& e : fs::directory_iterator(dir.file("again")))
    if (e.is_directory()) again.push_back(e.path());
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(data_lines((again[0] / "imu.csv").string()), live_samples);
  const auto replay_estimates = data_lines((again[0] / "estimate.tum").string());
  const std::size_t common = std::min(replay_estimates.size(), live_estimates.size());
  EXPECT_GT(common, 100u);
  for (std::size_t i = 0; i < common; ++i)
    ASSERT_EQ(replay_estimates[i], live_estimates[i]) << "estimate " << i;
}

}  // namespace
}  // namespace imud::e2e
