#pragma once
// Turns decoded x-IMU3 messages into ImuSamples: one per inertial message, carrying the latest
// magnetometer message not used yet (the device sends mag at a lower rate), scaled to µT by
// mag_uT_per_unit (x-IMU3 reports arbitrary units; without a scale the sample has no mag).
// Timestamps are the device's µs counter, unwrapped as a 64-bit counter.

#include "imud/drivers/tick_unwrapper.hpp"
#include "ximu3/decoder.hpp"
#include "imud/fusion/imu_sample.hpp"

#include <optional>

namespace imud::drivers::ximu3 {

struct AssemblerOptions {
  std::optional<double> mag_uT_per_unit;
};

class Ximu3Assembler {
 public:
  explicit Ximu3Assembler(AssemblerOptions options = {}) : options_(options) {}
  std::optional<fusion::ImuSample> add(const Message& message, std::int64_t host_receive_ns);
  void reset();
  const std::optional<Quaternion>& device_quaternion() const { return device_quaternion_; }

 private:
  AssemblerOptions options_;
  TickUnwrapper unwrapper_{64, TickPeriod{1'000, 1}};
  std::optional<Eigen::Vector3d> pending_mag_uT_;
  std::optional<Quaternion> device_quaternion_;
};

}  // namespace imud::drivers::ximu3
