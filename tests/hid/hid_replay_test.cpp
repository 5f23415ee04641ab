// Recording a HID device and replaying the recording: what HidSource hands its raw sink is a HID
// recording that replay: plays back through the same decoders, giving the same samples.

#include "real_data.hpp"

#include "imud/drivers/hid/hid_replay.hpp"
#include "imud/drivers/hid/hid_source.hpp"
#include "imud/drivers/open_source.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <fstream>
#include <string>
#include <vector>

namespace imud::drivers::hid {
namespace {

using namespace std::chrono_literals;

std::vector<fusion::ImuSample> drain(Source& source, const std::function<bool()>& done) {
  std::vector<fusion::ImuSample> out;
  const auto give_up = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < give_up) {
    fusion::ImuSample s;
    const auto status = source.read(s, 20ms);
    if (status == ReadStatus::sample) out.push_back(s);
    if (status == ReadStatus::end || (status == ReadStatus::timeout && done())) break;
  }
  return out;
}

void expect_same(const std::vector<fusion::ImuSample>& a, const std::vector<fusion::ImuSample>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE("sample " + std::to_string(i));
    EXPECT_EQ(a[i].timestamp_ns, b[i].timestamp_ns);
    EXPECT_EQ(a[i].host_receive_ns, b[i].host_receive_ns);
    EXPECT_EQ(a[i].gyro_rad_s, b[i].gyro_rad_s);  // the same bytes through the same arithmetic
    ASSERT_EQ(a[i].accel_m_s2.has_value(), b[i].accel_m_s2.has_value());
    if (a[i].accel_m_s2) {
      EXPECT_EQ(*a[i].accel_m_s2, *b[i].accel_m_s2);
    }
    ASSERT_EQ(a[i].mag_uT.has_value(), b[i].mag_uT.has_value());
    if (a[i].mag_uT) {
      EXPECT_EQ(*a[i].mag_uT, *b[i].mag_uT);
    }
  }
}

class RecordAndReplay : public ::testing::TestWithParam<const char*> {};

// The synthesised streams of tests/data/hid (with their unplugs and bad reports) recorded live and
// replayed from the file.
TEST_P(RecordAndReplay, ReplayGivesTheRecordedSamples) {
  std::string source_path = IMUD_SOURCE_DIR;
  source_path += "/tests/data/hid/";
  source_path += GetParam();
  source_path += ".hidrec";
  HidPlayback playback(read_hid_recording(source_path));
  HidSourceOptions options;
  options.first_backoff = 1ms;
  options.max_backoff = 1ms;
  HidSource live("hid:054c:09cc", options, playback.opener());
  std::string text;
  live.set_raw_sink([&](std::int64_t, std::span<const std::uint8_t> bytes) { text.append(bytes.begin(), bytes.end()); });
  const auto original = drain(live, [&] { return playback.finished(); });
  ASSERT_FALSE(original.empty());
  ASSERT_TRUE(text.starts_with(kHidRecordingHeader));

  std::string recorded = ::testing::TempDir();
  recorded += "/imud_";
  recorded += GetParam();
  recorded += ".hidrec";
  std::ofstream(recorded) << text;
  ASSERT_TRUE(is_hid_recording(recorded));
  const auto replay = open_source(parse_device_uri("replay:" + recorded + "?speed=max"));
  EXPECT_EQ(replay->driver(), "hid");  // not opened yet
  const auto replayed = drain(*replay, [] { return false; });
  EXPECT_EQ(replay->driver(), live.driver());
  expect_same(replayed, original);
  const auto c = dynamic_cast<HidReplaySource&>(*replay).counters();
  EXPECT_EQ(c.errors(), live.counters().errors());
  EXPECT_EQ(c.other_reports, live.counters().other_reports);
  std::filesystem::remove(recorded);
}

INSTANTIATE_TEST_SUITE_P(Streams, RecordAndReplay,
                         ::testing::Values("ds4_usb", "ds4_bluetooth", "dualsense_usb", "sensor_hub"));

TEST(HidRecordingFormat, ReceiveTimesRoundTrip) {
  const auto rec = parse_hid_recording(
      "# imud hid recording v1\ninput 5 at=123456789012 01 02\ninput 7 03\n", "t");
  ASSERT_EQ(rec.segments[0].size(), 2U);
  ASSERT_TRUE(rec.segments[0][0].receive_ns.has_value());
  EXPECT_EQ(*rec.segments[0][0].receive_ns, 123456789012);
  EXPECT_EQ(rec.segments[0][0].bytes, (std::vector<std::uint8_t>{1, 2}));
  EXPECT_FALSE(rec.segments[0][1].receive_ns.has_value());
  EXPECT_THROW(parse_hid_recording("# imud hid recording v1\ninput 5 at=12x 01\n", "t"), std::runtime_error);
}

TEST(HidRecordingFormat, ARepeatedHeaderDoesNotDoubleTheDescriptor) {
  // What imud writes when it created a device's source again during one recording.
  const std::string once = "# imud hid recording v1\ndevice vid=1234 pid=5678 bus=usb product=A\ndescriptor 05 20\n";
  const auto rec = parse_hid_recording(once + "input 0 01\n" + once + "input 5 02\n", "t");
  EXPECT_EQ(rec.device.report_descriptor, (std::vector<std::uint8_t>{0x05, 0x20}));
  EXPECT_EQ(rec.segments[0].size(), 2U);
}

TEST(HidReplay, RefusesLoopAndOtherFiles) {
  std::string path = IMUD_SOURCE_DIR;
  path += "/tests/data/hid/ds4_usb.hidrec";
  EXPECT_THROW(open_source(parse_device_uri("replay:" + path + "?loop=1")), std::invalid_argument);
  const std::string broken = ::testing::TempDir() + "/imud_broken.hidrec";
  std::ofstream(broken) << "# imud hid recording v1\nfrobnicate\n";
  try {
    open_source(parse_device_uri("replay:" + broken));
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(":2: unknown line"), std::string::npos) << e.what();
  }
  std::filesystem::remove(broken);
}

}  // namespace
}  // namespace imud::drivers::hid
