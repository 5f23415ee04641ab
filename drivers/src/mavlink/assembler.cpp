#include "mavlink/assembler.hpp"

namespace imud::drivers::mavlink {

void MavlinkAssembler::reset() {
  locked_.reset();
  unwrapper_.reset();
}

std::optional<fusion::ImuSample> MavlinkAssembler::add(const ImuMessage& m, std::int64_t host_receive_ns) {
  auto matches = [&m](const AssemblerOptions& o) {
    return (!o.msgid || *o.msgid == m.msgid) && (!o.sysid || *o.sysid == m.sysid) && (!o.compid || *o.compid == m.compid);
  };
  if (!matches(options_)) {
    ++other_streams_;
    return std::nullopt;
  }
  if (!locked_) {
    locked_ = AssemblerOptions{m.msgid, m.sysid, m.compid};
    unwrapper_.emplace(m.time_is_us ? 64U : 32U, TickPeriod{m.time_is_us ? 1'000 : 1'000'000, 1});
  }
  if (!matches(*locked_)) {
    ++other_streams_;
    return std::nullopt;
  }
  if (!m.gyro_valid) {
    ++without_gyro_;
    return std::nullopt;
  }
  fusion::ImuSample s;
  s.timestamp_ns = unwrapper_->unwrap_ns(m.time_ticks);
  s.host_receive_ns = host_receive_ns;
  s.gyro_rad_s = m.gyro_rad_s;
  if (m.accel_valid) s.accel_m_s2 = m.accel_m_s2;
  s.mag_uT = m.mag_uT;
  return s;
}

}  // namespace imud::drivers::mavlink
