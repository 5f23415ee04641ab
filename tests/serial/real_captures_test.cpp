// The decoders on what real devices sent (tests/data/real, README there for the sources). Expected
// numbers come from outside imud: tests/data/real/tools/mavlink_reference.py (common.xml's field
// order and pymavlink's rules, no imud code), the spec's scales, and for WitMotion the raw words the
// capture's own source (com-diag-hazer, Hazer/tst/unittest-dally.c) expects, with the vendor's
// scales (WT901BLECL datasheet §6.1).

#include "mavlink/decoder.hpp"
#include "mavlink/framer.hpp"
#include "imud/drivers/serial/protocol_detector.hpp"
#include "imud/drivers/raw_capture.hpp"
#include "imud/drivers/tlog.hpp"
#include "witmotion/decoder.hpp"
#include "witmotion/framer.hpp"
#include "imud/fusion/imu_sample.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <random>
#include <regex>

namespace imud::serial_test {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

constexpr double kG = 9.80665;
constexpr double kDeg = std::numbers::pi / 180.0;

fs::path real(const std::string& name) {
  return fs::path(IMUD_SOURCE_DIR) / "tests" / "data" / "real" / name;
}

Bytes read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

std::vector<fusion::ImuSample> decode_all(std::string_view p, const Bytes& bytes,
                                          const drivers::ProtocolOptions& o = {}) {
  auto decoder = drivers::make_sample_decoder(p, o);
  decoder->feed(bytes, 0);
  std::vector<fusion::ImuSample> out;
  fusion::ImuSample s;
  while (decoder->next_sample(s)) out.push_back(s);
  return out;
}

/// The WitMotion packets as the hazer test declares them (C array of hex bytes).
std::vector<Bytes> witmotion_packets() {
  std::ifstream in(real("witmotion/wt901blecl_packets.txt"));
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  std::vector<Bytes> packets;
  const std::regex row("\\{([^{}]*)\\}");
  const std::regex hex("0x([0-9a-fA-F]{2})");
  for (auto r = std::sregex_iterator(text.begin(), text.end(), row); r != std::sregex_iterator(); ++r) {
    Bytes p;
    const std::string body = (*r)[1];
    for (auto h = std::sregex_iterator(body.begin(), body.end(), hex); h != std::sregex_iterator(); ++h)
      p.push_back(static_cast<std::uint8_t>(std::stoul((*h)[1], nullptr, 16)));
    packets.push_back(p);
  }
  return packets;
}

TEST(RealPx4, MavlinkV1AndV2HighresImuAreBothDecoded) {
  const auto samples = decode_all("mavlink", read_bytes(real("mavlink/px4_GH-5.bin")));
  // mavlink_reference.py: 7 v1 and 14 v2 HIGHRES_IMU frames (the first IMU message is v1 105).
  ASSERT_EQ(samples.size(), 21U);
  const auto& s = samples.front();
  EXPECT_EQ(s.timestamp_ns, 2'114'170'000);
  // first v1 105: xacc −0.31771814823150635, yacc −0.3681640028953552, zacc −9.178885459899902 (FRD)
  EXPECT_NEAR(s.accel_m_s2->x(), -0.31771814823150635, 1e-7);
  EXPECT_NEAR(s.accel_m_s2->y(), 0.3681640028953552, 1e-7);
  EXPECT_NEAR(s.accel_m_s2->z(), 9.178885459899902, 1e-6);
  EXPECT_NEAR(s.gyro_rad_s.x(), -0.0027173683047294617, 1e-9);
  EXPECT_NEAR(s.gyro_rad_s.y(), -0.00041669607162475586, 1e-9);
  ASSERT_TRUE(s.mag_uT);
  EXPECT_NEAR(s.mag_uT->x(), 33.30000042915344, 1e-5);  // 0.333 gauss
  EXPECT_NEAR(s.mag_uT->z(), -47.699999809265137, 1e-5);
  EXPECT_EQ(samples[7].timestamp_ns, 17'009'214'000);  // the first v2 frame follows the v1 ones
}

TEST(RealArduPilot, RawImuIsScaledAsArduPilotSendsIt) {
  const auto samples = decode_all("mavlink", read_bytes(real("mavlink/ardupilot_raw_imu.mavlink")));
  ASSERT_EQ(samples.size(), 63U);  // mavlink_reference.py: 63 RAW_IMU frames, nothing else with IMU data
  const auto& s = samples.front();
  EXPECT_EQ(s.timestamp_ns, 14'840'273'721'000);
  // xacc −7, yacc 43, zacc −1005 milli-g (FRD); xgyro 0, ygyro 4, zgyro 0 mrad/s; no compass (zeros)
  EXPECT_NEAR(s.accel_m_s2->x(), -7 * kG * 1e-3, 1e-12);
  EXPECT_NEAR(s.accel_m_s2->y(), -43 * kG * 1e-3, 1e-12);
  EXPECT_NEAR(s.accel_m_s2->z(), 1005 * kG * 1e-3, 1e-12);
  EXPECT_NEAR(s.gyro_rad_s.y(), -0.004, 1e-12);
  EXPECT_FALSE(s.mag_uT);
  // A controller on the bench: every reading is within 3 % of one g, as milli-g units give.
  for (const auto& x : samples) EXPECT_NEAR(x.accel_m_s2->norm(), kG, 0.03 * kG);
}

TEST(RealArduPilot, RawImuAsCountsIsNotUsedAndSaysWhy) {
  const auto o = drivers::parse_protocol_options(drivers::parse_device_uri("serial:/dev/x?mavlink_raw_imu=counts"));
  auto decoder = drivers::make_sample_decoder("mavlink", o);
  decoder->feed(read_bytes(real("mavlink/ardupilot_raw_imu.mavlink")), 0);
  fusion::ImuSample s;
  EXPECT_FALSE(decoder->next_sample(s));
  const auto& unused = decoder->unused_frames();
  ASSERT_TRUE(unused.contains("MAVLink 2 RAW_IMU (27)"));
  EXPECT_EQ(unused.at("MAVLink 2 RAW_IMU (27)"), 63U);
  EXPECT_EQ(unused.at("MAVLink 2 HEARTBEAT (0)"), 32U);
  EXPECT_EQ(unused.at("MAVLink 2 ATTITUDE (30)"), 123U);
}

std::vector<fusion::ImuSample> replay_tlog(const std::string& uri) {
  auto source = drivers::make_tlog_source(drivers::parse_device_uri(uri));
  std::vector<fusion::ImuSample> out;
  fusion::ImuSample s;
  while (true) {
    const auto status = source->read(s, std::chrono::milliseconds(100));
    if (status == drivers::ReadStatus::end) break;
    if (status == drivers::ReadStatus::sample) out.push_back(s);
  }
  return out;
}

TEST(RealTlog, ArduPlaneTelemetryLogPlaysThroughTheMavlinkDecoders) {
  const std::string path = real("mavlink/arduplane_sitl_vtol.tlog").string();
  EXPECT_TRUE(drivers::is_tlog(path));
  const auto raw = replay_tlog("replay:" + path + "?speed=max");
  ASSERT_EQ(raw.size(), 795U);  // mavlink_reference.py --tlog: 795 v1 RAW_IMU, the first IMU message
  EXPECT_EQ(raw.front().timestamp_ns, 608'582'234'000);
  // The tlog's own receive time (big-endian µs) of the first frame: 0x000572ED02B6D368.
  EXPECT_EQ(raw.front().host_receive_ns, static_cast<std::int64_t>(0x000572ED02B6D368ULL) * 1000);
  EXPECT_NEAR(raw.front().gyro_rad_s.z(), 0.231, 1e-12);  // zgyro −231 mrad/s FRD
  ASSERT_TRUE(raw.front().mag_uT);
  EXPECT_NEAR(raw.front().mag_uT->z(), 54.1, 1e-12);  // zmag −541 mG FRD

  // ArduPilot fills RAW_IMU and SCALED_IMU2 (milli-g by the spec) from the same kind of sensor: in
  // SITL they agree, which is what says RAW_IMU is in milli-g and mrad/s there.
  const auto scaled2 = replay_tlog("replay:" + path + "?speed=max&mavlink_msgid=116");
  ASSERT_EQ(scaled2.size(), 796U);
  EXPECT_EQ(scaled2.front().timestamp_ns, 608'582'000'000);
  EXPECT_LE((scaled2.front().accel_m_s2.value() - raw.front().accel_m_s2.value()).norm(), 3 * kG * 1e-3);
  EXPECT_LE((scaled2.front().gyro_rad_s - raw.front().gyro_rad_s).norm(), 3e-3);
}

TEST(RealWitmotionBle, PacketsDecodeToTheWordsTheirSourceExpectsWithTheVendorScales) {
  const auto packets = witmotion_packets();
  ASSERT_EQ(packets.size(), 8U);
  for (const auto& p : packets) ASSERT_EQ(p.size(), drivers::witmotion::kBleFrameSize);
  namespace wit = drivers::witmotion;
  // hazer EXPECTED[0]: 0xffd7, 0xffd7, 0x0827 | 0, 0, 0 | 0xff33, 0x00c8, 0x5c6d
  const auto combined = std::get<wit::Combined>(wit::decode(packets[0]).value());
  EXPECT_NEAR(combined.accel_m_s2.x(), -41 / 32768.0 * 16 * kG, 1e-12);
  EXPECT_NEAR(combined.accel_m_s2.z(), 2087 / 32768.0 * 16 * kG, 1e-12);
  EXPECT_EQ(combined.gyro_rad_s, Eigen::Vector3d::Zero());
  EXPECT_NEAR(combined.roll_pitch_yaw_rad.x(), -205 / 32768.0 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(combined.roll_pitch_yaw_rad.z(), 23661 / 32768.0 * std::numbers::pi, 1e-12);  // 129.97°
  // Register reply 0x3A: HX 0x012c, HY 0xff16, HZ 0xfe90 in mG.
  const auto mag = std::get<wit::Mag>(wit::decode(packets[5]).value());
  EXPECT_EQ(mag.raw_counts, (std::array<std::int16_t, 3>{300, -234, -368}));
  EXPECT_NEAR(mag.mag_uT->x(), 30.0, 1e-12);
  EXPECT_NEAR(mag.mag_uT->norm(), std::sqrt(300.0 * 300 + 234 * 234 + 368 * 368) / 10,
              1e-9);  // 52 µT: Earth's field
  // Register reply 0x51: Q0..Q3 0x361a, 0xfe5a, 0xff60, 0x73fc / 32768.
  const auto q = std::get<wit::Quaternion>(wit::decode(packets[7]).value()).wxyz;
  EXPECT_NEAR(q[0], 13850 / 32768.0, 1e-12);
  EXPECT_NEAR(q[3], 29692 / 32768.0, 1e-12);
  // Scalar first: the quaternion's yaw is the angle packet's (129.97°) — with the scalar last it
  // would be a rotation of 2·acos(0.906) about another axis.
  const double yaw = std::atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] * q[2] + q[3] * q[3]));
  EXPECT_NEAR(yaw, combined.roll_pitch_yaw_rad.z(), 1.5 * kDeg);
  // Replies imud does not use: the time registers (0x30…) and the temperature (0x40).
  EXPECT_EQ(wit::decode(packets[1]).error(), drivers::DecodeError::unsupported_message);
  EXPECT_EQ(wit::decode(packets[6]).error(), drivers::DecodeError::unsupported_message);
}

TEST(RealWitmotionBle, StreamGivesOneSampleAndIsDetected) {
  Bytes stream;
  for (const auto& p : witmotion_packets()) stream.insert(stream.end(), p.begin(), p.end());
  const auto samples = decode_all("witmotion", stream);
  ASSERT_EQ(samples.size(), 1U);  // one 0x61 packet; the magnetometer reply comes after it
  EXPECT_NEAR(samples[0].accel_m_s2->z(), 2087 / 32768.0 * 16 * kG, 1e-12);
  drivers::ProtocolDetector detector;
  EXPECT_EQ(detector.feed(stream, 0), drivers::find_serial_protocol("witmotion"));
}

/// Random bytes as a fast link delivers them: WitMotion's checks pass on some 11-byte windows
/// (counted here independently), and none of it may become a sample or a detected protocol.
TEST(Noise, RandomBytesGiveNoWitmotionSampleAndNoProtocol) {
  std::mt19937 rng(20261216);
  Bytes noise(4 << 20);
  for (auto& b : noise) b = static_cast<std::uint8_t>(rng());
  std::size_t passing = 0;
  for (std::size_t i = 0; i + 11 <= noise.size(); ++i) {
    if (noise[i] != 0x55 || noise[i + 1] < 0x50 || noise[i + 1] > 0x5F) continue;
    unsigned sum = 0;
    for (std::size_t k = 0; k < 10; ++k) sum += noise[i + k];
    if ((sum & 0xFF) == noise[i + 10]) ++passing;
  }
  EXPECT_GT(passing, 0U);  // about one in 2^20 bytes: frames a single checksum would accept
  EXPECT_TRUE(decode_all("witmotion", noise).empty());
  // BNO08x UART-RVC: 0xAA 0xAA, an 8-bit sum and the angle ranges; two frames in a row for a sample.
  EXPECT_TRUE(decode_all("bno08x-rvc", noise).empty());
  drivers::ProtocolDetector detector;
  for (std::size_t i = 0; i < (1U << 20); i += 4096)  // detection feeds byte by byte: 1 MiB is enough
    ASSERT_FALSE(detector.feed(std::span(noise).subspan(i, 4096), 0));
}

}  // namespace
}  // namespace imud::serial_test
