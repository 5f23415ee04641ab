#pragma once
// Turns BNO08x UART-RVC frames into ImuSamples. RVC sends no angular rate, only the device's own
// orientation and the acceleration, so the sample's gyro is the rotation between two consecutive
// orientations over their interval (ω = 2·log(q₁⁻¹·q₂)/Δt, in the body frame): the first frame,
// and the first after a gap of more than kMaxGapFrames, make no sample. At 0.01° per count and
// 100 Hz that rate has a resolution of about 1 °/s. Time is the frame index (8 bits, one count per
// 10 ms), unwrapped. The device's orientation rides along as device_q_world_body_wxyz.

#include "bno08x_rvc/decoder.hpp"
#include "imud/drivers/tick_unwrapper.hpp"
#include "imud/fusion/imu_sample.hpp"

#include <optional>

namespace imud::drivers::bno08x_rvc {

class RvcAssembler {
 public:
  static constexpr std::int64_t kMaxGapFrames = 10;

  std::optional<fusion::ImuSample> add(const Frame& frame, std::int64_t host_receive_ns);
  void reset();

 private:
  TickUnwrapper unwrapper_{8, TickPeriod{kFramePeriod_ns, 1}};
  std::optional<Eigen::Vector4d> last_q_wxyz_;
  std::int64_t last_ns_ = 0;
};

}  // namespace imud::drivers::bno08x_rvc
