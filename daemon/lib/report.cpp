#include "report.hpp"

#include "imud/fusion/euler.hpp"

#include <array>
#include <cmath>
#include <numbers>

namespace imud::daemon {

using json = nlohmann::ordered_json;
using fusion::Quat;
using fusion::Vec3;

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

/// gpsd never prints null; a non-finite value is left out instead.
void put(json& j, const char* key, double value) {
  if (std::isfinite(value)) j[key] = value;
}

void put_vec(json& j, const char* kx, const char* ky, const char* kz, const Vec3& v, double scale) {
  put(j, kx, v.x() * scale);
  put(j, ky, v.y() * scale);
  put(j, kz, v.z() * scale);
}

double wrap_360(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w < 0) w += 360.0;
  if (w >= 360.0) w -= 360.0;
  return w;
}

const Quat& q_ned_enu() {
  static const Quat q(0.0, std::numbers::sqrt2 / 2, std::numbers::sqrt2 / 2, 0.0);
  return q;
}

const Quat& q_flu_frd() {
  static const Quat q(0.0, 1.0, 0.0, 0.0);
  return q;
}

json status_flags(std::uint32_t status) {
  static constexpr std::array<std::pair<std::uint32_t, const char*>, 6> kNames{{
      {fusion::kStatusInitializing, "initializing"},
      {fusion::kStatusAtRest, "rest"},
      {fusion::kStatusAccelRejected, "accel_rejected"},
      {fusion::kStatusMagDisturbed, "mag_disturbed"},
      {fusion::kStatusGap, "gap"},
      {fusion::kStatusSaturated, "saturated"},
  }};
  json flags = json::array();
  for (const auto& [bit, name] : kNames)
    if (status & bit) flags.push_back(name);
  return flags;
}

}  // namespace

Quat quat_in_frame(const Quat& q_enu_body, WorldFrame frame) {
  if (frame == WorldFrame::enu) return q_enu_body;
  return (q_ned_enu() * q_enu_body * q_flu_frd()).normalized();
}

Vec3 body_vector_in_frame(const Vec3& v_body, WorldFrame frame) {
  if (frame == WorldFrame::enu) return v_body;
  return {v_body.x(), -v_body.y(), -v_body.z()};
}

json att_object(const std::string& device, const fusion::Estimate& e, WorldFrame frame, std::int64_t unix_ns,
                std::optional<std::int64_t> t_in_ns) {
  static const fusion::EulerSequence kZyx{{2, 1, 0}, fusion::EulerFrame::intrinsic};
  json j{{"class", "ATT"}, {"device", device}, {"time", iso8601_utc(unix_ns)}};

  const Quat q_enu = e.q_world_body.normalized();
  const auto enu = fusion::euler_from_quat(kZyx, q_enu);
  put(j, "heading", wrap_360(90.0 - enu.angles_rad[0] * kDegPerRad));

  const Quat q = quat_in_frame(q_enu, frame);
  const auto angles = frame == WorldFrame::enu ? enu : fusion::euler_from_quat(kZyx, q);
  put(j, "pitch", angles.angles_rad[1] * kDegPerRad);
  put(j, "roll", angles.angles_rad[2] * kDegPerRad);
  put(j, "yaw", angles.angles_rad[0] * kDegPerRad);

  put_vec(j, "gyro_x", "gyro_y", "gyro_z", body_vector_in_frame(e.omega_body_rad_s, frame), kDegPerRad);
  if (e.accel_m_s2) put_vec(j, "acc_x", "acc_y", "acc_z", body_vector_in_frame(*e.accel_m_s2, frame), 1.0);
  if (e.mag_uT) put_vec(j, "mag_x", "mag_y", "mag_z", body_vector_in_frame(*e.mag_uT, frame), 1.0);

  if (q.coeffs().allFinite()) j["q_world_body"] = {q.w(), q.x(), q.y(), q.z()};
  j["imud_frame"] = std::string(frame_name(frame));
  const Vec3 bias_deg_s = body_vector_in_frame(e.gyro_bias_rad_s, frame) * kDegPerRad;
  if (bias_deg_s.allFinite()) j["imud_gyro_bias"] = {bias_deg_s.x(), bias_deg_s.y(), bias_deg_s.z()};
  j["imud_status"] = e.status;
  j["imud_flags"] = status_flags(e.status);
  j["imud_t_ns"] = e.timestamp_ns;
  if (t_in_ns) j["imud_t_in_ns"] = *t_in_ns;
  return j;
}

json imu_object(const std::string& device, const fusion::ImuSample& s, std::int64_t unix_ns,
                std::optional<std::int64_t> t_in_ns) {
  json j{{"class", "IMU"}, {"device", device}, {"time", iso8601_utc(unix_ns)}};
  put_vec(j, "gyro_x", "gyro_y", "gyro_z", s.gyro_rad_s, kDegPerRad);
  if (s.accel_m_s2) put_vec(j, "acc_x", "acc_y", "acc_z", *s.accel_m_s2, 1.0);
  if (s.mag_uT) put_vec(j, "mag_x", "mag_y", "mag_z", *s.mag_uT, 1.0);
  j["imud_t_ns"] = s.timestamp_ns;
  if (t_in_ns) j["imud_t_in_ns"] = *t_in_ns;
  return j;
}

}  // namespace imud::daemon
