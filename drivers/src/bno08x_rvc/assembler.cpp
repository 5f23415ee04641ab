#include "bno08x_rvc/assembler.hpp"

#include <Eigen/Geometry>

#include <cmath>

namespace imud::drivers::bno08x_rvc {

namespace {

Eigen::Quaterniond quat(const Eigen::Vector4d& wxyz) { return {wxyz[0], wxyz[1], wxyz[2], wxyz[3]}; }

/// The body-frame rotation vector taking q1 to q2 (rad).
Eigen::Vector3d rotation_between(const Eigen::Quaterniond& q1, const Eigen::Quaterniond& q2) {
  Eigen::Quaterniond dq = q1.conjugate() * q2;
  if (dq.w() < 0) dq.coeffs() = -dq.coeffs();  // the short way round
  const double s = dq.vec().norm();
  if (s < 1e-15) return Eigen::Vector3d::Zero();
  return dq.vec() / s * (2.0 * std::atan2(s, dq.w()));
}

}  // namespace

std::optional<fusion::ImuSample> RvcAssembler::add(const Frame& frame, std::int64_t host_receive_ns) {
  const std::int64_t t_ns = unwrapper_.unwrap_ns(frame.index);
  const Eigen::Vector4d q = quaternion_wxyz(frame.yaw_rad, frame.pitch_rad, frame.roll_rad);
  const std::optional<Eigen::Vector4d> last = last_q_wxyz_;
  const std::int64_t dt_ns = t_ns - last_ns_;
  last_q_wxyz_ = q;
  last_ns_ = t_ns;
  if (!last || dt_ns <= 0 || dt_ns > kMaxGapFrames * kFramePeriod_ns) return std::nullopt;
  fusion::ImuSample s;
  s.timestamp_ns = t_ns;
  s.host_receive_ns = host_receive_ns;
  s.gyro_rad_s = rotation_between(quat(*last), quat(q)) / (static_cast<double>(dt_ns) * 1e-9);
  s.accel_m_s2 = frame.accel_m_s2;
  s.device_q_world_body_wxyz = q;
  return s;
}

void RvcAssembler::reset() {
  unwrapper_.reset();
  last_q_wxyz_.reset();
  last_ns_ = 0;
}

}  // namespace imud::drivers::bno08x_rvc
