// x-IMU3 decoder on hand-written lines and hand-stuffed binary messages, assembler, encoder.

#include "reference_frames.hpp"

#include "ximu3/assembler.hpp"
#include "ximu3/decoder.hpp"
#include "imud/drivers/ximu3/encoder.hpp"
#include "ximu3/framer.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <string>

namespace imud::serial_test {
namespace {

namespace xio = drivers::ximu3;
using drivers::DecodeError;
constexpr double kDeg = std::numbers::pi / 180.0;

Bytes text(const std::string& s) { return Bytes(s.begin(), s.end()); }

drivers::Decoded<xio::Message> decode_text(const std::string& s) { return xio::decode(text(s)); }

TEST(Ximu3Decode, AsciiInertialInDegreesAndG) {
  const auto d = decode_text("I,2779,10.0,-20.0,30.0,0.0,0.5,-1.0\r");
  ASSERT_TRUE(d.ok()) << to_string(d.error());
  const auto& m = std::get<xio::Inertial>(d.value());
  EXPECT_EQ(m.timestamp_us, 2779U);
  EXPECT_DOUBLE_EQ(m.gyro_rad_s.x(), 10.0 * kDeg);
  EXPECT_DOUBLE_EQ(m.gyro_rad_s.y(), -20.0 * kDeg);
  EXPECT_DOUBLE_EQ(m.accel_m_s2.y(), 0.5 * 9.80665);
  EXPECT_DOUBLE_EQ(m.accel_m_s2.z(), -9.80665);
}

TEST(Ximu3Decode, AsciiMagAndQuaternion) {
  const auto m = decode_text("M,5,0.25,-0.5,1");
  ASSERT_TRUE(m.ok());
  EXPECT_DOUBLE_EQ(std::get<xio::Magnetometer>(m.value()).field_au.y(), -0.5);
  const auto q = decode_text("Q,6,1,0,0,0");
  ASSERT_TRUE(q.ok());
  EXPECT_DOUBLE_EQ(std::get<xio::Quaternion>(q.value()).wxyz[0], 1.0);
}

TEST(Ximu3Decode, BinaryInertialAfterUnstuffing) {
  xio::Ximu3Framer framer;
  framer.feed(kXimu3BinaryInertial);
  const auto frame = framer.next_frame();
  ASSERT_TRUE(frame);
  const auto d = xio::decode(*frame);
  ASSERT_TRUE(d.ok()) << to_string(d.error());
  const auto& m = std::get<xio::Inertial>(d.value());
  EXPECT_EQ(m.timestamp_us, 2779U);
  EXPECT_DOUBLE_EQ(m.gyro_rad_s.z(), 30.0 * kDeg);
  EXPECT_DOUBLE_EQ(m.accel_m_s2.z(), -9.80665);
}

TEST(Ximu3Decode, RejectsWithReason) {
  EXPECT_EQ(decode_text("I,1,2,3").error(), DecodeError::truncated);
  EXPECT_EQ(decode_text("I,1,2,3,4,5,6,7,8").error(), DecodeError::oversized);
  EXPECT_EQ(decode_text("I,1,2,x,4,5,6,7").error(), DecodeError::malformed);
  EXPECT_EQ(decode_text("I,-1,2,3,4,5,6,7").error(), DecodeError::malformed);
  EXPECT_EQ(decode_text("I,1,2,,4,5,6,7").error(), DecodeError::malformed);
  EXPECT_EQ(decode_text("I,1,nan,3,4,5,6,7").error(), DecodeError::non_finite);
  EXPECT_EQ(decode_text("A,1,2,3,4").error(), DecodeError::unsupported_message);
  EXPECT_EQ(decode_text("{\"ping\":null}").error(), DecodeError::unsupported_message);
  EXPECT_EQ(xio::decode(Bytes{0xC9, 1, 2, 3}).error(), DecodeError::truncated);
  EXPECT_EQ(xio::decode(Bytes(40, 0xC9)).error(), DecodeError::oversized);
  EXPECT_EQ(xio::decode(Bytes{}).error(), DecodeError::truncated);
}

TEST(Ximu3Assembler, MagRidesOnTheNextInertialOnce) {
  xio::Ximu3Assembler a({2.0});
  EXPECT_FALSE(a.add(decode_text("M,5,1,2,3").value(), 0));
  const auto s1 = a.add(decode_text("I,10,0,0,0,0,0,1").value(), 1);
  ASSERT_TRUE(s1);
  EXPECT_EQ(s1->timestamp_ns, 10'000);
  ASSERT_TRUE(s1->mag_uT);
  EXPECT_DOUBLE_EQ(s1->mag_uT->z(), 6.0);
  const auto s2 = a.add(decode_text("I,20,0,0,0,0,0,1").value(), 2);
  ASSERT_TRUE(s2);
  EXPECT_FALSE(s2->mag_uT);
}

TEST(Ximu3Encoder, BinaryMessageMatchesHandStuffed) {
  fusion::ImuSample s;
  s.timestamp_ns = 2'779'000;
  s.gyro_rad_s = Eigen::Vector3d(10.0, -20.0, 30.0) * kDeg;
  s.accel_m_s2 = Eigen::Vector3d(0.0, 0.5, -1.0) * 9.80665;
  Bytes out;
  xio::encode_sample(s, xio::Encoding::binary, std::nullopt, out);
  EXPECT_EQ(out, kXimu3BinaryInertial);
}

TEST(Ximu3Encoder, AsciiAndBinaryRoundTrip) {
  fusion::ImuSample s;
  s.timestamp_ns = 987'654'321'000;
  s.gyro_rad_s = {0.123456, -1.5, 3.0};
  s.accel_m_s2 = Eigen::Vector3d(0.3, -0.2, 9.7);
  s.mag_uT = Eigen::Vector3d(22.0, -4.0, 41.0);
  for (const auto encoding : {xio::Encoding::ascii, xio::Encoding::binary}) {
    Bytes out;
    xio::encode_sample(s, encoding, 50.0, out);
    xio::Ximu3Framer framer;
    xio::Ximu3Assembler assembler({50.0});
    framer.feed(out);
    std::optional<fusion::ImuSample> got;
    std::vector<xio::Message> messages;
    while (const auto f = framer.next_frame()) {
      const auto d = xio::decode(*f);
      ASSERT_TRUE(d.ok()) << to_string(d.error());
      messages.push_back(d.value());
    }
    ASSERT_EQ(messages.size(), 2U);  // I then M: feed M first so the mag rides on I
    assembler.add(messages[1], 0);
    got = assembler.add(messages[0], 0);
    ASSERT_TRUE(got);
    EXPECT_EQ(got->timestamp_ns, 987'654'321'000);
    // ASCII carries 6 significant digits, binary float32.
    const double tol = encoding == xio::Encoding::ascii ? 1e-5 : 1e-6;
    EXPECT_LE((got->gyro_rad_s - s.gyro_rad_s).cwiseAbs().maxCoeff(), tol * 10);
    EXPECT_LE((*got->accel_m_s2 - *s.accel_m_s2).cwiseAbs().maxCoeff(), tol * 20);
    EXPECT_LE((*got->mag_uT - *s.mag_uT).cwiseAbs().maxCoeff(), tol * 100);
  }
}

}  // namespace
}  // namespace imud::serial_test
