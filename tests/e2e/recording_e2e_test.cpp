// Recording and replay through the real binary: a clean shutdown leaves complete files, and the
// recording replayed through replay:…?speed=max gives the live run's estimates, sample for sample.

#include "imud_process.hpp"

#include <gtest/gtest.h>

#include <signal.h>

namespace imud::e2e {
namespace {

namespace fs = std::filesystem;

bool ends_with_newline(const std::string& path) {
  const std::string text = read_text(path);
  return !text.empty() && text.back() == '\n';
}

/// Runs imud on `device` recording into `record_dir` until `atts` ATT reports went out, then stops
/// it with `sig`; returns the device's recording directory.
fs::path record_live(const ScratchDir& dir, const std::string& device, const std::string& record_dir, int atts,
                     int sig, const std::string& log_name) {
  ImudProcess imud({"--device", device, "--record", record_dir, "--listen", "127.0.0.1:0"}, dir.file(log_name));
  const auto port = imud.wait_for_port();
  EXPECT_NE(port, 0) << imud.log();
  if (port == 0) return {};
  {
    Client c(port);
    c.send("?WATCH={\"enable\":true,\"json\":true};");
    for (int i = 0; i < atts; ++i)
      if (!c.next_of("ATT").is_object()) break;
  }
  imud.signal(sig);
  EXPECT_EQ(imud.wait_exit(), 0) << imud.log();
  return only_device_dir(record_dir);
}

/// Replays a recording as fast as possible, recording again; returns the new device directory.
fs::path replay_recording(const ScratchDir& dir, const fs::path& recorded, const std::string& record_dir) {
  ImudProcess imud({"--device", "replay:" + (recorded / "imu.csv").string() + "?speed=max", "--record", record_dir,
                    "--listen", "127.0.0.1:0"},
                   dir.file("replay.log"));
  EXPECT_TRUE(imud.wait_for_log("end of data", 120s)) << imud.log();
  imud.signal(SIGTERM);
  EXPECT_EQ(imud.wait_exit(), 0) << imud.log();
  return only_device_dir(record_dir);
}

void expect_complete_recording(const fs::path& d) {
  const std::string csv = (d / "imu.csv").string(), tum = (d / "estimate.tum").string();
  ASSERT_TRUE(fs::exists(csv));
  ASSERT_TRUE(fs::exists(tum));
  EXPECT_TRUE(ends_with_newline(csv));
  EXPECT_TRUE(ends_with_newline(tum));
  const auto samples = data_lines(csv);
  const auto estimates = data_lines(tum);
  EXPECT_GT(samples.size(), 100u);
  EXPECT_GT(estimates.size(), 100u);
  EXPECT_LE(estimates.size(), samples.size());
  for (const auto& line : samples) ASSERT_EQ(std::count(line.begin(), line.end(), ','), 9) << line;
  for (const auto& line : estimates) ASSERT_EQ(std::count(line.begin(), line.end(), ' '), 7) << line;
}

void expect_identical_replay(const ScratchDir& dir, const fs::path& live) {
  const fs::path replayed = replay_recording(dir, live, dir.file("rec_replay"));
  EXPECT_EQ(data_lines((replayed / "imu.csv").string()), data_lines((live / "imu.csv").string()));
  const auto live_estimates = data_lines((live / "estimate.tum").string());
  const auto replay_estimates = data_lines((replayed / "estimate.tum").string());
  ASSERT_EQ(replay_estimates.size(), live_estimates.size());
  for (std::size_t i = 0; i < live_estimates.size(); ++i)
    ASSERT_EQ(replay_estimates[i], live_estimates[i]) << "estimate " << i << " differs";
}

TEST(ImudRecordingE2e, SigtermLeavesCompleteFilesAndReplayGivesIdenticalEstimates) {
  ScratchDir dir("record_replay");
  write_motion_csv(dir.file("motion.csv"), 3000, 1000.0);
  const fs::path live =
      record_live(dir, "replay:" + dir.file("motion.csv") + "?loop=1&speed=2", dir.file("rec_live"), 1500, SIGTERM, "live.log");
  ASSERT_FALSE(live.empty());
  expect_complete_recording(live);
  expect_identical_replay(dir, live);
}

TEST(ImudRecordingE2e, SimulatorRecordingReplaysToIdenticalEstimates) {
  ScratchDir dir("record_sim");
  const fs::path live = record_live(dir, "sim:turntable", dir.file("rec_live"), 300, SIGINT, "live.log");
  ASSERT_FALSE(live.empty());
  expect_complete_recording(live);
  expect_identical_replay(dir, live);
}

TEST(ImudRecordingE2e, RefusesToOverwriteARecording) {
  ScratchDir dir("record_twice");
  write_motion_csv(dir.file("motion.csv"), 100, 1000.0);
  const std::string device = "replay:" + dir.file("motion.csv") + "?speed=max";
  {
    ImudProcess imud({"--device", device, "--record", dir.file("rec"), "--listen", "127.0.0.1:0"}, dir.file("1.log"));
    ASSERT_TRUE(imud.wait_for_log("end of data")) << imud.log();
    imud.signal(SIGTERM);
    EXPECT_EQ(imud.wait_exit(), 0);
  }
  ImudProcess again({"--device", device, "--record", dir.file("rec"), "--listen", "127.0.0.1:0"}, dir.file("2.log"));
  const auto code = again.wait_exit();
  ASSERT_TRUE(code.has_value());
  EXPECT_NE(*code, 0);
  EXPECT_NE(again.log().find("already holds a recording"), std::string::npos) << again.log();
}

}  // namespace
}  // namespace imud::e2e
