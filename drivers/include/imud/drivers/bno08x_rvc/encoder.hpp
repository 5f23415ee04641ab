#pragma once
// BNO08x UART-RVC encoder for the simulator as a device. The simulator gives rates, RVC sends
// orientation: the encoder integrates the samples' gyro (SimAttitude: yaw 0 at the start, as the
// device starts its yaw at reset) and sends a frame every 10 ms of sample time (the device's fixed
// 100 Hz), its index counting the 10 ms periods since the first sample.

#include "imud/drivers/sim_attitude.hpp"
#include "imud/fusion/imu_sample.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace imud::drivers::bno08x_rvc {

class RvcEncoder {
 public:
  /// Appends a frame when one is due at this sample's time.
  void encode(const fusion::ImuSample& sample, std::vector<std::uint8_t>& out);

 private:
  SimAttitude attitude_;
  bool started_ = false;
  std::int64_t first_ns_ = 0;
  std::int64_t next_frame_ns_ = 0;
};

/// One frame of these values (angles in degrees, acceleration in m/s²), rounded to the wire's units.
std::vector<std::uint8_t> encode_frame(std::uint8_t index, double yaw_deg, double pitch_deg, double roll_deg,
                                       const Eigen::Vector3d& accel_m_s2);

}  // namespace imud::drivers::bno08x_rvc
