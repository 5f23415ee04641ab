// The reader thread asks the publishers for room only for a source that says it is unpaced
// (drivers::Pacing): a replay at speed=max, never one paced to its sample times.

#include "device_runner.hpp"
#include "temp_dir.hpp"

#include "imud/drivers/open_source.hpp"
#include "imud/formats/euroc_csv.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

namespace imud::daemon {
namespace {

/// Replays `path` at `speed` to the end; returns how often the runner called wait_for_room and
/// how many samples it published.
std::pair<int, std::size_t> replay(const std::string& path, const std::string& speed) {
  const auto uri = drivers::parse_device_uri("replay:" + path + "?speed=" + speed);
  std::atomic<int> waits{0};
  std::atomic<std::size_t> samples{0};
  RunnerSinks sinks;
  sinks.on_device = [](const DeviceInfo&) {};
  sinks.on_reports = [&](std::shared_ptr<const ReportBatch> batch) { samples += batch->size(); };
  sinks.wait_for_room = [&](const std::atomic<bool>&) { ++waits; };
  DeviceRunner runner("dev", drivers::open_source(uri), fusion::TrackerConfig{}, std::move(sinks));
  runner.start();
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!runner.finished() && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  runner.stop();
  return {waits.load(), samples.load()};
}

TEST(DeviceRunner, WaitsForRoomOnlyForAnUnpacedSource) {
  imud::testing::TempDir dir("runner");
  const std::string path = dir.file("imu.csv");
  constexpr int kSamples = 200;  // 2 s at 100 Hz
  {
    formats::EurocCsvWriter csv(path, /*with_mag=*/false);
    for (int i = 0; i < kSamples; ++i) {
      fusion::ImuSample s;
      s.timestamp_ns = 1'000'000'000 + std::int64_t{i} * 10'000'000;
      s.accel_m_s2 = Eigen::Vector3d(0.0, 0.0, 9.81);
      csv.write(s);
    }
  }
  const auto [unpaced_waits, unpaced_samples] = replay(path, "max");
  EXPECT_EQ(unpaced_samples, static_cast<std::size_t>(kSamples));
  EXPECT_GE(unpaced_waits, 1);  // before every read
  const auto [paced_waits, paced_samples] = replay(path, "100");  // 2 s of samples in 20 ms
  EXPECT_EQ(paced_samples, static_cast<std::size_t>(kSamples));
  EXPECT_EQ(paced_waits, 0);
}

}  // namespace
}  // namespace imud::daemon
