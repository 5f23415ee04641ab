// The recorder's writer thread: a disk that takes nothing never stalls the thread that publishes
// (a device's reader thread in imud); a full queue drops and counts exactly what did not fit, and
// what was queued is written once the disk is back.

#include "recorder.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace imud::daemon {
namespace {

std::shared_ptr<const ReportBatch> batch_at(std::int64_t first_ms, std::size_t n) {
  auto batch = std::make_shared<ReportBatch>(n);
  for (std::size_t k = 0; k < n; ++k) {
    (*batch)[k].sample.timestamp_ns = (first_ms + static_cast<std::int64_t>(k)) * 1'000'000;
    (*batch)[k].sample.accel_m_s2 = Eigen::Vector3d(0.0, 0.0, 9.81);
  }
  return batch;
}

std::vector<std::string> csv_data_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') out.push_back(line);
  return out;
}

TEST(Recorder, ADiskThatTakesNothingDropsAndCountsInsteadOfStallingThePublisher) {
  imud::testing::TempDir dir;
  const std::string root = dir.file("rec");
  // raw.bin as a FIFO that nobody reads yet: the writer thread blocks opening it, as on a disk that
  // has stopped answering.
  std::filesystem::create_directories(root + "/dev");
  const std::string fifo = root + "/dev/raw.bin";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  constexpr std::size_t kLimit = 8;
  Recorder recorder(root, {"dev"}, {"serial:/dev/ttyUSB0"}, kLimit);
  recorder.start();
  const std::uint8_t bytes[] = {0xaa, 0xbb, 0xcc};
  recorder.record_raw(0, 1000, bytes);
  // The writer has taken the chunk once the queue is empty; from then on it is stuck in open().
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (recorder.queued() != 0 && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_EQ(recorder.queued(), 0u);

  // A reader thread would publish this; were it written here, the test would hang in the FIFO.
  constexpr std::size_t kBatches = 100, kPerBatch = 4;
  for (std::size_t i = 0; i < kBatches; ++i)
    recorder.publish(0, batch_at(static_cast<std::int64_t>(i * kPerBatch + 1), kPerBatch));
  EXPECT_EQ(recorder.queued(), kLimit);
  EXPECT_EQ(recorder.dropped(), kBatches - kLimit);

  // The disk comes back: a reader takes the raw bytes, and stop() writes what was queued.
  std::string raw;
  std::thread drain([&] {
    const int fd = ::open(fifo.c_str(), O_RDONLY);
    if (fd < 0) return;
    char chunk[4096];
    for (ssize_t n; (n = ::read(fd, chunk, sizeof chunk)) > 0;) raw.append(chunk, static_cast<std::size_t>(n));
    ::close(fd);
  });
  recorder.stop();
  drain.join();

  // The first kLimit batches, whole and in order: samples 1 … kLimit·kPerBatch ms.
  const auto lines = csv_data_lines(root + "/dev/imu.csv");
  ASSERT_EQ(lines.size(), kLimit * kPerBatch);
  EXPECT_EQ(lines.front().substr(0, lines.front().find(',')), "1000000");
  EXPECT_EQ(lines.back().substr(0, lines.back().find(',')), std::to_string(kLimit * kPerBatch * 1'000'000));
  // raw.bin ends with the one record: int64 receive_ns 1000, uint32 length 3, the bytes (little-endian).
  const std::string record = std::string("\xe8\x03\0\0\0\0\0\0", 8) + std::string("\x03\0\0\0", 4) + "\xaa\xbb\xcc";
  ASSERT_GE(raw.size(), record.size());
  EXPECT_EQ(raw.substr(raw.size() - record.size()), record);
  EXPECT_EQ(raw.rfind("# imud raw capture", 0), 0u) << raw.substr(0, 40);
}

TEST(Recorder, AnUnpacedSourceWaitsForRoomInsteadOfDropping) {
  imud::testing::TempDir dir;
  const std::string root = dir.file("rec");
  constexpr std::size_t kLimit = 4;
  Recorder recorder(root, {"dev"}, {"replay:x.csv?speed=max"}, kLimit);
  recorder.start();
  std::atomic<bool> stop{false};
  constexpr std::size_t kBatches = 2000;
  for (std::size_t i = 0; i < kBatches; ++i) {
    ASSERT_TRUE(recorder.wait_for_room(std::chrono::steady_clock::now() + std::chrono::seconds(30), stop));
    recorder.publish(0, batch_at(static_cast<std::int64_t>(i + 1), 1));
  }
  recorder.stop();
  EXPECT_EQ(recorder.dropped(), 0u);
  EXPECT_EQ(csv_data_lines(root + "/dev/imu.csv").size(), kBatches);
}

}  // namespace
}  // namespace imud::daemon
