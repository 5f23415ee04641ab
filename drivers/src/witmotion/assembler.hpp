#pragma once
// Turns decoded WitMotion frames into ImuSamples. The device sends one group of frames per output
// period (time, accel, gyro, angle, mag, …, in register order, which the user configures), and a
// group has no marker. A group is complete when
//   - a frame type already in the current group arrives (the next group has started), or
//   - the current group holds every type the previous complete group held (so after the first
//     group a sample goes out with its last frame, without waiting a period).
// A completed group becomes one sample when it has a gyro frame; groups without one are counted and
// dropped. The sample's time is the host receive time of the gyro frame (the protocol has no device
// clock worth using: 0x50 is a settable calendar time with ms resolution); smoothing host times is
// a later stage's job (HostTimeSmoother).
// The Bluetooth family's 0x61 packet is a whole sample by itself; its magnetometer comes in register
// replies (0x71), each attached to the next sample.

#include "witmotion/decoder.hpp"
#include "imud/fusion/imu_sample.hpp"

#include <cstdint>
#include <optional>

namespace imud::drivers::witmotion {

class WitmotionAssembler {
 public:
  /// Adds one decoded frame received at host time `host_receive_ns`; returns a sample when the
  /// frame completes a group.
  std::optional<fusion::ImuSample> add(const Message& message, std::int64_t host_receive_ns);
  void reset();

  std::uint64_t groups_without_gyro() const { return groups_without_gyro_; }
  /// The device's own orientation estimate from the latest 0x59 frame, scalar first.
  const std::optional<Quaternion>& device_quaternion() const { return device_quaternion_; }

 private:
  std::optional<fusion::ImuSample> close_group();

  unsigned seen_mask_ = 0;      // bit (type − 0x50) for each frame type in the current group
  unsigned expected_mask_ = 0;  // the previous complete group's types
  std::optional<Eigen::Vector3d> accel_m_s2_, gyro_rad_s_, mag_uT_;
  std::optional<Eigen::Vector3d> reply_mag_uT_;  // Bluetooth family: the latest unused reply
  std::int64_t gyro_host_ns_ = 0;
  std::optional<Quaternion> device_quaternion_;
  std::uint64_t groups_without_gyro_ = 0;
};

}  // namespace imud::drivers::witmotion
