// BNO08x UART-RVC: the datasheet's own example frame, the frame checks, the rate derived from the
// device's orientations, detection among the other protocols, and the simulator's encoder.

#include "reference_frames.hpp"

#include "bno08x_rvc/assembler.hpp"
#include "bno08x_rvc/decoder.hpp"
#include "bno08x_rvc/framer.hpp"
#include "imud/drivers/bno08x_rvc/encoder.hpp"
#include "imud/drivers/serial/protocol_detector.hpp"
#include "imud/drivers/serial/sample_decoder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace imud::serial_test {
namespace {

namespace rvc = drivers::bno08x_rvc;
constexpr double kDeg = std::numbers::pi / 180.0;

std::vector<fusion::ImuSample> decode_all(const Bytes& stream) {
  auto decoder = drivers::make_sample_decoder("bno08x-rvc");
  decoder->feed(stream, 7);
  std::vector<fusion::ImuSample> out;
  fusion::ImuSample s;
  while (decoder->next_sample(s)) out.push_back(s);
  return out;
}

TEST(Bno08xRvc, DatasheetExampleDecodesToItsStatedValues) {
  const auto f = rvc::decode(kRvcDatasheetExample);
  ASSERT_TRUE(f) << drivers::to_string(f.error());
  EXPECT_EQ(f->index, 222);
  EXPECT_NEAR(f->yaw_rad, 0.01 * kDeg, 1e-12);
  EXPECT_NEAR(f->pitch_rad, -1.10 * kDeg, 1e-12);
  EXPECT_NEAR(f->roll_rad, 20.85 * kDeg, 1e-12);
  // The datasheet's own conversions, to its three decimals: −3.638, −0.196, 9.581 m/s².
  EXPECT_NEAR(f->accel_m_s2.x(), -3.638, 5e-4);
  EXPECT_NEAR(f->accel_m_s2.y(), -0.196, 5e-4);
  EXPECT_NEAR(f->accel_m_s2.z(), 9.581, 5e-4);
  EXPECT_EQ(rvc::checksum(kRvcDatasheetExample), 0xE7);
}

TEST(Bno08xRvc, HandBuiltFrameMatchesTheDatasheetExample) {
  // The same fields through the test's own sum give the datasheet's bytes, checksum included.
  EXPECT_EQ(rvc_frame(222, 1, -110, 2085, -371, -20, 977), kRvcDatasheetExample);
}

TEST(Bno08xRvc, FrameChecks) {
  Bytes bad_sum = kRvcDatasheetExample;
  bad_sum[18] ^= 0x01;
  EXPECT_EQ(rvc::decode(bad_sum).error(), drivers::DecodeError::bad_checksum);
  Bytes bad_header = kRvcDatasheetExample;
  bad_header[1] = 0xAB;
  EXPECT_EQ(rvc::decode(bad_header).error(), drivers::DecodeError::bad_start);
  EXPECT_EQ(rvc::decode(std::span(kRvcDatasheetExample).first(18)).error(), drivers::DecodeError::truncated);
  // Angles outside the datasheet's ranges (yaw, roll ±180°, pitch ±90°), with a good sum.
  EXPECT_EQ(rvc::decode(rvc_frame(0, 18001, 0, 0, 0, 0, 1000)).error(), drivers::DecodeError::malformed);
  EXPECT_EQ(rvc::decode(rvc_frame(0, 0, -9001, 0, 0, 0, 1000)).error(), drivers::DecodeError::malformed);
  EXPECT_EQ(rvc::decode(rvc_frame(0, 0, 0, -18001, 0, 0, 1000)).error(), drivers::DecodeError::malformed);
  EXPECT_TRUE(rvc::decode(rvc_frame(0, -18000, 9000, 18000, 0, 0, 1000)));
}

TEST(Bno08xRvc, FramerResynchronisesAndCountsBadSums) {
  Bytes bad = kRvcDatasheetExample;
  bad[10] ^= 0x40;
  // Garbage with a lone 0xAA, a frame with a bad sum, then two good ones split anywhere.
  const Bytes stream = cat({Bytes{0x00, 0xAA, 0x13}, bad, kRvcDatasheetExample, rvc_frame(223, 0, 0, 0, 0, 0, 1000)});
  rvc::RvcFramer framer;
  int frames = 0;
  for (std::size_t i = 0; i < stream.size(); i += 7) {
    framer.feed(std::span(stream).subspan(i, std::min<std::size_t>(7, stream.size() - i)));
    while (const auto f = framer.next_frame()) {
      EXPECT_EQ(f->size(), rvc::kFrameSize);
      ++frames;
    }
  }
  EXPECT_EQ(frames, 2);
  EXPECT_EQ(framer.counters().bad_checksums, 1U);
}

TEST(Bno08xRvc, RateIsTheTurnBetweenConsecutiveOrientations) {
  // Yaw 0 → 1.00° in one frame (10 ms): 100 °/s about body z. Then pitch 0 → 0.50° at yaw 1°: about
  // body y, 50 °/s (the body-frame rate of a pure pitch change at zero roll).
  const auto samples = decode_all(cat({rvc_frame(10, 0, 0, 0, 0, 0, 1000), rvc_frame(11, 100, 0, 0, 0, 0, 1000),
                                       rvc_frame(12, 100, 50, 0, 0, 0, 1000)}));
  ASSERT_EQ(samples.size(), 2U);  // the first frame has no predecessor
  EXPECT_NEAR((samples[0].gyro_rad_s - Eigen::Vector3d(0, 0, 100 * kDeg)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((samples[1].gyro_rad_s - Eigen::Vector3d(0, 50 * kDeg, 0)).norm(), 0.0, 1e-9);
  EXPECT_EQ(samples[1].timestamp_ns - samples[0].timestamp_ns, 10'000'000);
  EXPECT_EQ(samples[0].host_receive_ns, 7);
  EXPECT_NEAR(samples[0].accel_m_s2->z(), 9.80665, 1e-12);
  // The device's orientation rides along: yaw 1° about z is (cos 0.5°, 0, 0, sin 0.5°).
  ASSERT_TRUE(samples[0].device_q_world_body_wxyz);
  const Eigen::Vector4d expected(std::cos(0.5 * kDeg), 0, 0, std::sin(0.5 * kDeg));
  EXPECT_NEAR((*samples[0].device_q_world_body_wxyz - expected).norm(), 0.0, 1e-12);
}

TEST(Bno08xRvc, IndexWrapsAndGapsRestartTheRate) {
  const auto wrapped = decode_all(cat({rvc_frame(255, 0, 0, 0, 0, 0, 1000), rvc_frame(0, -100, 0, 0, 0, 0, 1000)}));
  ASSERT_EQ(wrapped.size(), 1U);
  EXPECT_NEAR(wrapped[0].gyro_rad_s.z(), -100 * kDeg, 1e-9);
  // 20 frames lost: more than kMaxGapFrames, so no rate from across the gap.
  EXPECT_TRUE(decode_all(cat({rvc_frame(10, 0, 0, 0, 0, 0, 1000), rvc_frame(31, 100, 0, 0, 0, 0, 1000)})).empty());
  // Yaw across ±180°: 179.50° → −179.50° is a 1° turn the short way.
  const auto across = decode_all(cat({rvc_frame(1, 17950, 0, 0, 0, 0, 1000), rvc_frame(2, -17950, 0, 0, 0, 0, 1000)}));
  ASSERT_EQ(across.size(), 1U);
  EXPECT_NEAR(across[0].gyro_rad_s.z(), 100 * kDeg, 1e-9);
}

TEST(Bno08xRvc, DetectedAfterGarbageAndNotFromTwoFrames) {
  const Bytes garbage = {0x00, 0xAA, 0x55, 0x0A, 0xAA, 0xAA, 0x0A};
  Bytes three = garbage;
  for (std::uint8_t i = 0; i < 3; ++i) three = cat({three, rvc_frame(i, 0, 0, 0, 0, 0, 1000)});
  drivers::ProtocolDetector d;
  EXPECT_EQ(d.feed(three, 0), drivers::find_serial_protocol("bno08x-rvc"));
  drivers::ProtocolDetector two;
  EXPECT_EQ(two.feed(cat({rvc_frame(0, 0, 0, 0, 0, 0, 1000), rvc_frame(1, 0, 0, 0, 0, 0, 1000)}), 0), nullptr);
}

TEST(Bno08xRvc, EncoderWritesTheDatasheetExample) {
  const auto f = rvc::encode_frame(222, 0.01, -1.10, 20.85,
                                   Eigen::Vector3d(-371, -20, 977) * 1e-3 * fusion::kStandardGravity_m_s2);
  EXPECT_EQ(f, kRvcDatasheetExample);
}

TEST(Bno08xRvc, EncoderIntegratesTheSimulatorsRatesAndDecoderRecoversThem) {
  // A level device turning at 30 °/s about z, sampled at 200 Hz: frames go out every 10 ms, and the
  // decoded rate is the turn between them (quantised to 0.01°, so within 1 °/s).
  rvc::RvcEncoder encoder;
  Bytes stream;
  for (int k = 0; k < 201; ++k) {
    fusion::ImuSample s;
    s.timestamp_ns = k * 5'000'000LL;
    s.gyro_rad_s = {0, 0, 30 * kDeg};
    s.accel_m_s2 = Eigen::Vector3d(0, 0, fusion::kStandardGravity_m_s2);
    encoder.encode(s, stream);
  }
  EXPECT_EQ(stream.size(), 101 * rvc::kFrameSize);
  const auto samples = decode_all(stream);
  ASSERT_EQ(samples.size(), 100U);
  for (const auto& s : samples) EXPECT_NEAR(s.gyro_rad_s.z(), 30 * kDeg, 1.0 * kDeg);
  // After 1 s the device's yaw is 30°.
  const auto& q = *samples.back().device_q_world_body_wxyz;
  EXPECT_NEAR(2 * std::atan2(q[3], q[0]), 30 * kDeg, 0.01 * kDeg);
}

}  // namespace
}  // namespace imud::serial_test
