#pragma once
// Turns decoded MAVLink IMU messages into ImuSamples. A flight controller may send several IMUs
// (ArduPilot: RAW_IMU, SCALED_IMU2, SCALED_IMU3; PX4: HIGHRES_IMU per instance) and mixing
// them would feed one tracker three sensors. So the assembler follows one stream: the (sysid,
// compid, msgid) given in the options, or else the first IMU message it sees; the others are
// counted and ignored. Device times are unwrapped (time_boot_ms is a u32 that wraps after 49 days).

#include "mavlink/decoder.hpp"
#include "imud/drivers/tick_unwrapper.hpp"
#include "imud/fusion/imu_sample.hpp"

#include <cstdint>
#include <optional>

namespace imud::drivers::mavlink {

struct AssemblerOptions {
  std::optional<std::uint32_t> msgid;  // 26, 27, 105, 116 or 129; nullopt: the first seen
  std::optional<std::uint8_t> sysid;
  std::optional<std::uint8_t> compid;
};

class MavlinkAssembler {
 public:
  explicit MavlinkAssembler(AssemblerOptions options = {}) : options_(options) {}

  std::optional<fusion::ImuSample> add(const ImuMessage& message, std::int64_t host_receive_ns);
  void reset();

  std::uint64_t other_streams() const { return other_streams_; }
  std::uint64_t without_gyro() const { return without_gyro_; }

 private:
  AssemblerOptions options_;
  std::optional<AssemblerOptions> locked_;
  std::optional<TickUnwrapper> unwrapper_;
  std::uint64_t other_streams_ = 0;
  std::uint64_t without_gyro_ = 0;
};

}  // namespace imud::drivers::mavlink
