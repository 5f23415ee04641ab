#include "imud/drivers/mavlink/encoder.hpp"

#include "imud/drivers/byte_order.hpp"
#include "mavlink/crc.hpp"
#include "mavlink/decoder.hpp"

namespace imud::drivers::mavlink {

std::vector<std::uint8_t> encode_highres_imu(const fusion::ImuSample& sample, const FrameHeader& header) {
  std::vector<std::uint8_t> payload;
  payload.reserve(63);
  append_u64_le(payload, static_cast<std::uint64_t>(sample.timestamp_ns < 0 ? 0 : sample.timestamp_ns / 1000));
  // "+ 0.0" turns −0 into +0, so zeros go out as zero bytes (and can be cut from the end).
  auto put_flu_as_frd = [&](const Eigen::Vector3d& v, double divisor) {
    append_f32_le(payload, static_cast<float>(v.x() / divisor + 0.0));
    append_f32_le(payload, static_cast<float>(-v.y() / divisor + 0.0));
    append_f32_le(payload, static_cast<float>(-v.z() / divisor + 0.0));
  };
  std::uint16_t updated = 0x038;
  put_flu_as_frd(sample.accel_m_s2.value_or(Eigen::Vector3d::Zero()), 1.0);
  if (sample.accel_m_s2) updated |= 0x007;
  put_flu_as_frd(sample.gyro_rad_s, 1.0);
  put_flu_as_frd(sample.mag_uT.value_or(Eigen::Vector3d::Zero()), 100.0);  // µT → gauss
  if (sample.mag_uT) updated |= 0x1C0;
  for (int i = 0; i < 4; ++i) append_f32_le(payload, 0.0F);  // pressures, altitude, temperature
  append_u16_le(payload, updated);
  payload.push_back(0);  // id (extension): first IMU
  while (payload.size() > 1 && payload.back() == 0) payload.pop_back();

  std::vector<std::uint8_t> frame;
  frame.reserve(kHeaderSize + payload.size() + kChecksumSize);
  for (const std::uint8_t b : {kStartV2, static_cast<std::uint8_t>(payload.size()), std::uint8_t{0}, std::uint8_t{0},
                               header.seq, header.sysid, header.compid, static_cast<std::uint8_t>(kMsgHighresImu),
                               std::uint8_t{0}, std::uint8_t{0}})
    frame.push_back(b);
  for (const auto b : payload) frame.push_back(b);
  const std::uint16_t crc = crc_accumulate(*crc_extra(kMsgHighresImu), crc16_mcrf4xx(std::span(frame).subspan(1)));
  append_u16_le(frame, crc);
  return frame;
}

}  // namespace imud::drivers::mavlink
