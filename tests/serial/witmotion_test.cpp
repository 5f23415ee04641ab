// WitMotion decoder on hand-built frames, the group assembler, and the encoder.

#include "reference_frames.hpp"

#include "witmotion/assembler.hpp"
#include "witmotion/decoder.hpp"
#include "imud/drivers/witmotion/encoder.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace imud::serial_test {
namespace {

namespace wit = drivers::witmotion;
using drivers::DecodeError;
constexpr double kDeg = std::numbers::pi / 180.0;

template <class T>
T decoded_as(const Bytes& frame, const wit::DecodeOptions& options = {}) {
  const auto d = wit::decode(frame, options);
  EXPECT_TRUE(d.ok()) << to_string(d.error());
  return std::get<T>(d.value());
}

TEST(WitmotionDecode, Acceleration) {
  const auto a = decoded_as<wit::Accel>(kWitAccel);
  EXPECT_DOUBLE_EQ(a.accel_m_s2.z(), 9.80665);  // 2048 / 32768 × 16 g
  EXPECT_DOUBLE_EQ(a.accel_m_s2.x(), 0.0);
  EXPECT_DOUBLE_EQ(a.temperature_c, 25.0);
}

TEST(WitmotionDecode, AccelRangeIsAnOption) {
  wit::DecodeOptions o;
  o.accel_range_g = 2.0;
  EXPECT_DOUBLE_EQ(decoded_as<wit::Accel>(kWitAccel, o).accel_m_s2.z(), 9.80665 / 8.0);
}

TEST(WitmotionDecode, AngularVelocitySigned) {
  const auto g = decoded_as<wit::Gyro>(kWitGyro);
  EXPECT_DOUBLE_EQ(g.gyro_rad_s.x(), 15.625 * kDeg);
  EXPECT_DOUBLE_EQ(g.gyro_rad_s.y(), -15.625 * kDeg);
  EXPECT_DOUBLE_EQ(g.gyro_rad_s.z(), 0.0);
}

TEST(WitmotionDecode, AngleMagQuaternionTime) {
  const auto angle = decoded_as<wit::Angle>(kWitAngle);
  EXPECT_DOUBLE_EQ(angle.roll_pitch_yaw_rad.x(), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(angle.roll_pitch_yaw_rad.z(), -std::numbers::pi / 2);
  const auto mag = decoded_as<wit::Mag>(kWitMag);
  EXPECT_EQ(mag.raw_counts, (std::array<std::int16_t, 3>{100, -100, 300}));
  EXPECT_FALSE(mag.mag_uT);  // no scale, no µT
  wit::DecodeOptions o;
  o.mag_uT_per_count = 0.5;
  EXPECT_DOUBLE_EQ(decoded_as<wit::Mag>(kWitMag, o).mag_uT->z(), 150.0);
  const auto q = decoded_as<wit::Quaternion>(kWitQuat);
  EXPECT_NEAR(q.wxyz[0], 1.0, 1e-4);
  o.quaternion_order = wit::QuaternionOrder::xyzw;
  EXPECT_NEAR(decoded_as<wit::Quaternion>(kWitQuat, o).wxyz[1], 1.0, 1e-4);  // first word is x
  const auto t = decoded_as<wit::ChipTime>(kWitTime);
  EXPECT_EQ(t.year, 2024);
  EXPECT_EQ(t.month, 3);
  EXPECT_EQ(t.second, 30);
  EXPECT_EQ(t.millisecond, 500);
}

TEST(WitmotionDecode, RejectsWithReason) {
  EXPECT_EQ(wit::decode(Bytes(kWitAccel.begin(), kWitAccel.end() - 1)).error(), DecodeError::truncated);
  EXPECT_EQ(wit::decode(cat({kWitAccel, {0x00}})).error(), DecodeError::oversized);
  EXPECT_EQ(wit::decode(Bytes{}).error(), DecodeError::truncated);
  Bytes bad = kWitAccel;
  bad[5] = 0x01;
  EXPECT_EQ(wit::decode(bad).error(), DecodeError::bad_checksum);
  Bytes start = kWitAccel;
  start[0] = 0x56;
  EXPECT_EQ(wit::decode(start).error(), DecodeError::bad_start);
  // 0x56 (pressure/altitude) is a valid frame imud does not use. Sum 55+56 = AB.
  EXPECT_EQ(wit::decode(Bytes{0x55, 0x56, 0, 0, 0, 0, 0, 0, 0, 0, 0xAB}).error(), DecodeError::unsupported_message);
}

TEST(WitmotionAssembler, GroupEndsWhenNextStartsThenAtTheLearnedLastFrame) {
  wit::WitmotionAssembler a;
  wit::DecodeOptions o;
  o.mag_uT_per_count = 1.0;
  auto add = [&](const Bytes& f, std::int64_t t) { return a.add(wit::decode(f, o).value(), t); };
  EXPECT_FALSE(add(kWitTime, 10));
  EXPECT_FALSE(add(kWitAccel, 11));
  EXPECT_FALSE(add(kWitGyro, 12));
  EXPECT_FALSE(add(kWitMag, 13));
  const auto first = add(kWitTime, 20);  // the next group starts: the first one is complete
  ASSERT_TRUE(first);
  EXPECT_EQ(first->timestamp_ns, 12);  // the gyro frame's arrival
  EXPECT_TRUE(first->accel_m_s2);
  EXPECT_DOUBLE_EQ(first->mag_uT->x(), 100.0);
  EXPECT_FALSE(add(kWitAccel, 21));
  EXPECT_FALSE(add(kWitGyro, 22));
  const auto second = add(kWitMag, 23);  // the learned group is complete: no waiting
  ASSERT_TRUE(second);
  EXPECT_EQ(second->timestamp_ns, 22);
}

TEST(WitmotionAssembler, GroupWithoutGyroIsCountedNotEmitted) {
  wit::WitmotionAssembler a;
  auto add = [&](const Bytes& f) { return a.add(wit::decode(f).value(), 0); };
  EXPECT_FALSE(add(kWitAccel));
  EXPECT_FALSE(add(kWitAccel));
  EXPECT_EQ(a.groups_without_gyro(), 2U);  // the second is complete as soon as it matches the first
}

TEST(WitmotionEncoder, FrameMatchesHandBuilt) {
  const auto f = wit::encode_frame(wit::FrameType::gyro, {256, -256, 0, 0});
  EXPECT_EQ(Bytes(f.begin(), f.end()), kWitGyro);
}

TEST(WitmotionEncoder, SampleRoundTripsWithinOneCount) {
  fusion::ImuSample s;
  s.gyro_rad_s = {1.0, -2.5, 0.3};
  s.accel_m_s2 = Eigen::Vector3d(0.1, -9.7, 3.0);
  s.mag_uT = Eigen::Vector3d(20.0, -5.0, 40.0);
  wit::DecodeOptions o;
  o.mag_uT_per_count = 0.15;
  Bytes bytes;
  wit::encode_sample(s, o, bytes);
  ASSERT_EQ(bytes.size(), 33U);
  const auto accel = std::get<wit::Accel>(wit::decode(std::span(bytes).subspan(0, 11), o).value());
  const auto gyro = std::get<wit::Gyro>(wit::decode(std::span(bytes).subspan(11, 11), o).value());
  const auto mag = std::get<wit::Mag>(wit::decode(std::span(bytes).subspan(22, 11), o).value());
  const double accel_lsb = 16 * 9.80665 / 32768, gyro_lsb = 2000 * kDeg / 32768;
  EXPECT_LE((accel.accel_m_s2 - *s.accel_m_s2).cwiseAbs().maxCoeff(), accel_lsb / 2 + 1e-12);
  EXPECT_LE((gyro.gyro_rad_s - s.gyro_rad_s).cwiseAbs().maxCoeff(), gyro_lsb / 2 + 1e-12);
  EXPECT_LE((*mag.mag_uT - *s.mag_uT).cwiseAbs().maxCoeff(), 0.15 / 2 + 1e-12);
}

TEST(WitmotionEncoder, SaturatesBeyondRange) {
  fusion::ImuSample s;
  s.gyro_rad_s = {100.0, -100.0, 0.0};  // beyond ±2000 °/s
  Bytes bytes;
  wit::encode_sample(s, {}, bytes);
  const auto gyro = std::get<wit::Gyro>(wit::decode(bytes).value());
  EXPECT_NEAR(gyro.gyro_rad_s.x(), 2000 * kDeg, 0.01);
  EXPECT_NEAR(gyro.gyro_rad_s.y(), -2000 * kDeg, 0.01);
}

}  // namespace
}  // namespace imud::serial_test
