// The simulator as a device source.

#include "imud/drivers/sim_source.hpp"
#include "imud/drivers/device_uri.hpp"
#include "imud/sim/simulation.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>

namespace {

using imud::drivers::make_sim_source;
using imud::drivers::parse_device_uri;
using imud::drivers::ReadStatus;
using namespace std::chrono_literals;

TEST(SimSource, BuiltinAsFastAsPossibleWithRateAndSeed) {
  auto src = make_sim_source(parse_device_uri("sim:turntable?speed=max&rate=100&seed=3"));
  EXPECT_EQ(src->driver(), "sim");
  EXPECT_EQ(src->uri(), "sim:turntable?speed=max&rate=100&seed=3");
  imud::fusion::ImuSample s;
  for (int k = 0; k < 50; ++k) {
    ASSERT_EQ(src->read(s, 0ms), ReadStatus::sample);
    EXPECT_EQ(s.timestamp_ns, k * 10'000'000LL);
    // 45 °/s = 0.785 rad/s, plus BMI088 noise (σ ≈ 2.4e-3 rad/s at 100 Hz) and 1e-3 quantization.
    EXPECT_NEAR(s.gyro_rad_s.norm(), 0.7853981633974483, 0.02);
    ASSERT_TRUE(s.accel_m_s2 && s.mag_uT);
  }
}

TEST(SimSource, IdealAtRestReadsExactlyPlusG) {
  auto src = make_sim_source(parse_device_uri("sim:at-rest?speed=max&ideal=1"));
  imud::fusion::ImuSample s;
  ASSERT_EQ(src->read(s, 0ms), ReadStatus::sample);
  EXPECT_EQ(*s.accel_m_s2, Eigen::Vector3d(0.0, 0.0, 9.80665));
  EXPECT_EQ(s.gyro_rad_s, Eigen::Vector3d::Zero());
}

TEST(SimSource, SameSeedSameSamples) {
  auto a = make_sim_source(parse_device_uri("sim:wobble?speed=max&seed=11"));
  auto b = make_sim_source(parse_device_uri("sim:wobble?speed=max&seed=11"));
  imud::fusion::ImuSample sa, sb;
  for (int k = 0; k < 100; ++k) {
    ASSERT_EQ(a->read(sa, 0ms), ReadStatus::sample);
    ASSERT_EQ(b->read(sb, 0ms), ReadStatus::sample);
    ASSERT_EQ(sa.gyro_rad_s, sb.gyro_rad_s);
    ASSERT_EQ(*sa.accel_m_s2, *sb.accel_m_s2);
  }
}

TEST(SimSource, BoundedScenarioFileEnds) {
  const std::string path = testing::TempDir() + "imud_sim_source_short.toml";
  std::ofstream(path) << "[body]\nmass = 1\ninertia = [1, 1, 1]\npivot = true\n[imu]\nrate = 100\n[run]\nduration = 0.05\n";
  auto src = make_sim_source(parse_device_uri("sim:" + path + "?speed=max"));
  imud::fusion::ImuSample s;
  int samples = 0;
  while (src->read(s, 0ms) == ReadStatus::sample) ++samples;
  EXPECT_EQ(samples, 6);  // t = 0, 10, 20, 30, 40, 50 ms
  EXPECT_EQ(src->read(s, 0ms), ReadStatus::end);
}

TEST(SimSource, PacedToRealTime) {
  // 10 Hz: the t = 0 sample comes at once; the next is 100 ms away, so a 5 ms read times out.
  auto src = make_sim_source(parse_device_uri("sim:at-rest?rate=10"));
  imud::fusion::ImuSample s;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(src->read(s, 5ms), ReadStatus::sample);
  EXPECT_EQ(src->read(s, 5ms), ReadStatus::timeout);
  ASSERT_EQ(src->read(s, 500ms), ReadStatus::sample);
  EXPECT_EQ(s.timestamp_ns, 100'000'000);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 99ms);
}

TEST(SimSource, PacedSamplesComeInBursts) {
  // 1 kHz in 10 ms bursts: t = 0 is due at once; t = 1 ms is held back to the 10 ms tick, and then
  // every sample due by that tick (t = 2 … 10 ms) is readable without waiting.
  auto src = make_sim_source(parse_device_uri("sim:at-rest?rate=1000&burst_ms=10"));
  imud::fusion::ImuSample s;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(src->read(s, 0ms), ReadStatus::sample);
  ASSERT_EQ(src->read(s, 500ms), ReadStatus::sample);
  EXPECT_EQ(s.timestamp_ns, 1'000'000);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 9ms);
  int more = 0;
  while (src->read(s, 0ms) == ReadStatus::sample) ++more;
  EXPECT_GE(more, 9);
}

TEST(SimSource, BurstOfZeroPacesEachSample) {
  auto src = make_sim_source(parse_device_uri("sim:at-rest?rate=100&burst_ms=0"));
  imud::fusion::ImuSample s;
  ASSERT_EQ(src->read(s, 0ms), ReadStatus::sample);
  ASSERT_EQ(src->read(s, 500ms), ReadStatus::sample);
  EXPECT_EQ(s.timestamp_ns, 10'000'000);
}

TEST(SimSource, BadUris) {
  EXPECT_THAT([] { make_sim_source(parse_device_uri("sim:nope")); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("at-rest, turntable, tumbling, wobble")));
  EXPECT_THAT([] { make_sim_source(parse_device_uri("sim:at-rest?rat=100")); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("unknown parameter 'rat'")));
  EXPECT_THAT([] { make_sim_source(parse_device_uri("sim:at-rest?rate=-5")); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("rate = -5 is outside its valid range [0.01, 1e+05]")));
  EXPECT_THAT([] { make_sim_source(parse_device_uri("sim:at-rest?rate=1e-300")); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("rate = 1e-300 is outside")));
  EXPECT_THAT([] { make_sim_source(parse_device_uri("sim:at-rest?speed=1e-300")); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("speed = 1e-300 is outside")));
  EXPECT_THAT(
      [] { make_sim_source(parse_device_uri("sim:at-rest?burst_ms=2.5")); },
      testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("burst_ms=2.5 is not a whole number (valid range [0, 1000])")));
  EXPECT_THROW(make_sim_source(parse_device_uri("sim:/nonexistent/file.toml")), imud::sim::ScenarioError);
}

}  // namespace
