// MAVLink v2 decoder on hand-built frames whose CRC comes from an independent bit-by-bit
// CRC-16/MCRF4XX, the stream assembler, and the HIGHRES_IMU encoder.

#include "reference_frames.hpp"

#include "mavlink/assembler.hpp"
#include "mavlink/crc.hpp"
#include "mavlink/decoder.hpp"
#include "imud/drivers/mavlink/encoder.hpp"
#include "mavlink/framer.hpp"

#include <gtest/gtest.h>

namespace imud::serial_test {
namespace {

namespace mav = drivers::mavlink;
using drivers::DecodeError;

TEST(MavlinkCrc, ReferenceAndLibraryMatchThePublishedCheckValue) {
  const Bytes check = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(reference_crc_mcrf4xx(check), 0x6F91);
  EXPECT_EQ(mav::crc16_mcrf4xx(check), 0x6F91);
}

TEST(MavlinkDecode, ScaledImuFrdToFluAndUnits) {
  const auto d = mav::decode(mavlink_scaled_imu());
  ASSERT_TRUE(d.ok()) << to_string(d.error());
  EXPECT_EQ(d->msgid, 26U);
  EXPECT_EQ(d->seq, 7);
  EXPECT_EQ(d->time_ticks, 1000U);
  EXPECT_FALSE(d->time_is_us);
  EXPECT_NEAR(d->accel_m_s2.z(), 9.80665, 1e-12);  // FRD −1000 mg → FLU +g
  EXPECT_NEAR(d->gyro_rad_s.x(), 0.1, 1e-12);
  EXPECT_NEAR(d->gyro_rad_s.y(), 0.05, 1e-12);  // FRD −50 mrad/s about y → FLU +0.05
  ASSERT_TRUE(d->mag_uT);
  EXPECT_NEAR(d->mag_uT->x(), 20.0, 1e-12);  // 200 mG = 20 µT
  EXPECT_NEAR(d->mag_uT->z(), 40.0, 1e-12);
  EXPECT_NEAR(*d->temperature_c, 25.0, 1e-12);
}

TEST(MavlinkDecode, HighresImuTruncatedPayloadIsZeroFilled) {
  const auto d = mav::decode(mavlink_highres_imu());
  ASSERT_TRUE(d.ok()) << to_string(d.error());
  EXPECT_EQ(d->time_ticks, 1'000'000U);
  EXPECT_TRUE(d->time_is_us);
  EXPECT_NEAR(d->accel_m_s2.x(), 1.0, 1e-6);
  EXPECT_NEAR(d->accel_m_s2.y(), -0.5, 1e-6);
  EXPECT_NEAR(d->accel_m_s2.z(), 9.80665, 1e-5);
  EXPECT_NEAR(d->gyro_rad_s.x(), 0.1, 1e-6);
  EXPECT_NEAR(d->gyro_rad_s.y(), -0.25, 1e-6);
  EXPECT_NEAR(d->gyro_rad_s.z(), 0.5, 1e-6);
  ASSERT_TRUE(d->mag_uT);
  EXPECT_NEAR(d->mag_uT->x(), 50.0, 1e-5);   // 0.5 gauss
  EXPECT_NEAR(d->mag_uT->z(), -25.0, 1e-5);  // FRD +0.25 gauss down → FLU −25 µT
  EXPECT_NEAR(*d->temperature_c, 2.0, 1e-6);
}

TEST(MavlinkDecode, V1FrameOfTheSameMessageDecodesAlike) {
  // The v2 SCALED_IMU's payload in a v1 frame: 0xFE, len, seq, sysid, compid, msgid (1 byte).
  const Bytes v2 = mavlink_scaled_imu();
  Bytes v1 = {0xFE, 22, v2[4], v2[5], v2[6], 26};
  v1.insert(v1.end(), v2.begin() + 10, v2.begin() + 10 + 22);  // no temperature extension in v1
  v1 = with_mavlink_crc(v1, 170);
  const auto d = mav::decode(v1);
  ASSERT_TRUE(d.ok()) << to_string(d.error());
  const auto d2 = mav::decode(v2);
  EXPECT_EQ(d->version, 1);
  EXPECT_EQ(d->msgid, 26U);
  EXPECT_EQ(d->seq, d2->seq);
  EXPECT_EQ(d->time_ticks, d2->time_ticks);
  EXPECT_EQ(d->accel_m_s2, d2->accel_m_s2);
  EXPECT_EQ(d->gyro_rad_s, d2->gyro_rad_s);
  EXPECT_FALSE(d->temperature_c);
  EXPECT_EQ(mav::describe_frame(v1), "MAVLink 1 SCALED_IMU (26)");
  // The framer returns it; the same frame with another length byte is no frame at all.
  mav::MavlinkFramer framer;
  framer.feed(v1);
  EXPECT_TRUE(framer.next_frame());
  Bytes other_length = {0xFE, 23, v2[4], v2[5], v2[6], 26};
  other_length.insert(other_length.end(), v2.begin() + 10, v2.begin() + 10 + 23);
  framer.feed(with_mavlink_crc(other_length, 170));
  EXPECT_FALSE(framer.next_frame());
}

TEST(MavlinkDecode, ScaledImuV1LengthHasNoTemperature) {
  Bytes f = mavlink_scaled_imu();
  f.resize(10 + 22);  // drop the temperature extension and the CRC
  f[1] = 22;
  const auto d = mav::decode(with_mavlink_crc(f, 170));
  ASSERT_TRUE(d.ok());
  EXPECT_FALSE(d->temperature_c);
  EXPECT_NEAR(d->accel_m_s2.z(), 9.80665, 1e-12);
}

TEST(MavlinkDecode, HighresFieldsUpdatedDecidesWhatIsPresent) {
  Bytes f = mavlink_highres_imu();
  f.resize(f.size() - 2);
  f[10 + 60] = 0x38;  // gyro only
  f[10 + 61] = 0x00;
  const auto d = mav::decode(with_mavlink_crc(f, 93));
  ASSERT_TRUE(d.ok());
  EXPECT_TRUE(d->gyro_valid);
  EXPECT_FALSE(d->accel_valid);
  EXPECT_FALSE(d->mag_uT);
}

TEST(MavlinkDecode, RejectsWithReason) {
  const Bytes good = mavlink_scaled_imu();
  EXPECT_EQ(mav::decode(Bytes(good.begin(), good.end() - 1)).error(), DecodeError::truncated);
  EXPECT_EQ(mav::decode(Bytes(good.begin(), good.begin() + 5)).error(), DecodeError::truncated);
  EXPECT_EQ(mav::decode(cat({good, {0}})).error(), DecodeError::oversized);
  Bytes bad = good;
  bad[12] ^= 0x40;
  EXPECT_EQ(mav::decode(bad).error(), DecodeError::bad_checksum);
  Bytes start = good;
  start[0] = 0xFC;
  EXPECT_EQ(mav::decode(start).error(), DecodeError::bad_start);
  Bytes v1 = good;  // a v2 frame with a v1 start byte reads as a v1 frame of another length
  v1[0] = 0xFE;
  EXPECT_EQ(mav::decode(v1).error(), DecodeError::oversized);
  EXPECT_EQ(mav::decode(mavlink_heartbeat()).error(), DecodeError::unsupported_message);
  Bytes flags = good;
  flags[2] = 0x02;
  EXPECT_EQ(mav::decode(flags).error(), DecodeError::malformed);
}

TEST(MavlinkDecode, SignedFrameDecodes) {
  Bytes f = mavlink_scaled_imu();
  f.resize(f.size() - 2);
  f[2] = 0x01;
  const Bytes signed_frame = cat({with_mavlink_crc(f, 170), Bytes(13, 0x77)});
  const auto d = mav::decode(signed_frame);
  ASSERT_TRUE(d.ok()) << to_string(d.error());
  EXPECT_NEAR(d->gyro_rad_s.x(), 0.1, 1e-12);
}

TEST(MavlinkAssembler, FollowsTheFirstStreamAndUnwrapsTimeBootMs) {
  mav::MavlinkAssembler a;
  auto scaled = [](std::uint32_t msgid, std::uint32_t time_ms) {
    mav::ImuMessage m;
    m.msgid = msgid;
    m.sysid = 1;
    m.compid = 1;
    m.time_ticks = time_ms;
    return m;
  };
  const auto s1 = a.add(scaled(26, 0xFFFFFFF0U), 5);
  ASSERT_TRUE(s1);
  EXPECT_EQ(s1->host_receive_ns, 5);
  EXPECT_FALSE(a.add(scaled(116, 0xFFFFFFF5U), 6));  // SCALED_IMU2: another IMU, ignored
  const auto s2 = a.add(scaled(26, 0x00000010U), 7);  // wrapped: 32 ms later
  ASSERT_TRUE(s2);
  EXPECT_EQ(s2->timestamp_ns - s1->timestamp_ns, 32'000'000);
  EXPECT_EQ(a.other_streams(), 1U);
}

TEST(MavlinkEncoder, HighresFrameMatchesHandBuilt) {
  // The hand-built frame's sample: FLU values of the FRD fields, time 1 s, no temperature.
  fusion::ImuSample s;
  s.timestamp_ns = 1'000'000'000;
  s.accel_m_s2 = Eigen::Vector3d(1.0, -0.5, 9.80665);
  s.gyro_rad_s = Eigen::Vector3d(0.1, -0.25, 0.5);
  s.mag_uT = Eigen::Vector3d(50.0, 0.0, -25.0);
  Bytes expected = mavlink_highres_imu();
  expected.resize(expected.size() - 2);
  expected[4] = 3;
  expected[10 + 56] = expected[10 + 57] = expected[10 + 58] = expected[10 + 59] = 0;  // temperature 0
  expected[10 + 61] = 0x01;  // fields_updated 0x01FF: no temperature bit
  expected = with_mavlink_crc(expected, 93);
  const Bytes encoded = mav::encode_highres_imu(s, {3, 1, 1});
  EXPECT_EQ(encoded, expected);
}

TEST(MavlinkEncoder, RoundTripWithinFloatPrecision) {
  fusion::ImuSample s;
  s.timestamp_ns = 123'456'789'000;
  s.gyro_rad_s = {0.3, -1.2, 2.5};
  s.accel_m_s2 = Eigen::Vector3d(0.2, 0.1, 9.81);
  const auto d = mav::decode(mav::encode_highres_imu(s, {}));
  ASSERT_TRUE(d.ok());
  EXPECT_LE((d->gyro_rad_s - s.gyro_rad_s).norm(), 1e-6);
  EXPECT_LE((d->accel_m_s2 - *s.accel_m_s2).norm(), 1e-5);
  EXPECT_FALSE(d->mag_uT);
  EXPECT_EQ(d->time_ticks, 123'456'789U);
}

}  // namespace
}  // namespace imud::serial_test
