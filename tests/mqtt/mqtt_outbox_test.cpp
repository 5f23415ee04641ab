// The bounded queue between the reader threads and the MQTT publisher thread.
#include "mqtt_outbox.hpp"

#include <gtest/gtest.h>

namespace imud::daemon {
namespace {

std::shared_ptr<const ReportBatch> batch_of(std::size_t n, std::int64_t first_t_ns) {
  auto b = std::make_shared<ReportBatch>(n);
  for (std::size_t i = 0; i < n; ++i) (*b)[i].unix_ns = first_t_ns + static_cast<std::int64_t>(i);
  return b;
}

std::vector<std::int64_t> times_of(const MqttOutbox::Work& work) {
  std::vector<std::int64_t> t;
  for (const auto& b : work.batches)
    for (std::size_t k = b.first; k < b.reports->size(); ++k) t.push_back((*b.reports)[k].unix_ns);
  return t;
}

TEST(MqttOutbox, KeepsOrderUnderTheLimit) {
  MqttOutbox box(2, 10);
  box.push_reports(0, batch_of(3, 0));
  box.push_reports(1, batch_of(2, 100));
  EXPECT_EQ(box.queued_reports(), 5u);
  const auto work = box.take(std::chrono::milliseconds(0));
  EXPECT_EQ(times_of(work), (std::vector<std::int64_t>{0, 1, 2, 100, 101}));
  EXPECT_EQ(work.batches[1].device, 1u);
  EXPECT_EQ(box.dropped_reports(), 0u);
  EXPECT_EQ(box.queued_reports(), 0u);
}

TEST(MqttOutbox, DropsTheOldestReportsWhenFull) {
  MqttOutbox box(1, 4);
  box.push_reports(0, batch_of(3, 0));
  box.push_reports(0, batch_of(3, 10));  // 6 > 4: the two oldest go
  EXPECT_EQ(times_of(box.take(std::chrono::milliseconds(0))), (std::vector<std::int64_t>{2, 10, 11, 12}));
  EXPECT_EQ(box.dropped_reports(), 2u);
}

TEST(MqttOutbox, ABatchLargerThanTheQueueKeepsItsNewest) {
  MqttOutbox box(1, 2);
  box.push_reports(0, batch_of(1, 0));
  box.push_reports(0, batch_of(5, 10));
  EXPECT_EQ(times_of(box.take(std::chrono::milliseconds(0))), (std::vector<std::int64_t>{13, 14}));
  EXPECT_EQ(box.dropped_reports(), 4u);
}

TEST(MqttOutbox, PresenceIsTheLatestPerDeviceAndNeverDropped) {
  MqttOutbox box(2, 1);
  box.set_device(1, DeviceInfo{"b", "sim", 5});
  box.set_device(1, DeviceInfo{"b", "sim", std::nullopt});
  box.push_reports(0, batch_of(3, 0));
  const auto work = box.take(std::chrono::milliseconds(0));
  ASSERT_EQ(work.devices.size(), 1u);
  EXPECT_EQ(work.devices[0].first, 1u);
  EXPECT_FALSE(work.devices[0].second.activated_unix_ns);
  EXPECT_TRUE(box.take(std::chrono::milliseconds(0)).empty());
}

TEST(MqttOutbox, WakeEndsAWait) {
  MqttOutbox box(1, 4);
  box.wake();
  const auto start = std::chrono::steady_clock::now();
  EXPECT_TRUE(box.take(std::chrono::seconds(10)).empty());
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}

}  // namespace
}  // namespace imud::daemon
