#include "imud/fusion/output_reference.hpp"

#include "imud/fusion/euler.hpp"

#include "degrees.hpp"

#include <cmath>
#include <numbers>

namespace imud::fusion {

namespace {

const EulerSequence kZyx{{2, 1, 0}, EulerFrame::intrinsic};

double yaw_rad(const Quat& q) { return euler_from_quat(kZyx, q.normalized()).angles_rad[0]; }

}  // namespace

std::optional<TareMode> parse_tare_mode(std::string_view text) {
  if (text == "heading") return TareMode::heading;
  if (text == "full") return TareMode::full;
  return std::nullopt;
}

std::string_view tare_mode_name(TareMode mode) { return mode == TareMode::heading ? "heading" : "full"; }

double heading_deg(const Quat& q_enu_body) {
  double h = std::fmod(90.0 - yaw_rad(q_enu_body) * detail::kDegPerRad, 360.0);
  if (h < 0.0) h += 360.0;
  if (h >= 360.0) h -= 360.0;
  return h;
}

OutputReference::OutputReference(std::optional<double> declination_deg) : declination_deg_(declination_deg) {
  if (declination_deg_) q_declination_ = elementary_rotation(2, -*declination_deg_ / detail::kDegPerRad);
}

void OutputReference::apply(Estimate& e) const {
  if (!declination_deg_ && !tare_.active()) return;
  const bool body_side = tare_.active() && tare_.mode == TareMode::full;
  const Quat q_magnetic = body_side ? Quat(e.q_world_body * tare_.q_body) : e.q_world_body;
  if (declination_deg_ && !tare_.active()) e.magnetic_heading_deg = heading_deg(q_magnetic);
  const Quat q_published_world = tare_.q_world * q_declination_;
  e.q_world_body = (q_published_world * q_magnetic).normalized();
  // A world vector turns with the world side only: the body side is undone by the body vectors'
  // own turn (R(q q_b) R(q_b)ᵀ a = R(q) a).
  if (e.accel_world_m_s2) e.accel_world_m_s2 = Vec3(q_published_world * *e.accel_world_m_s2);
  if (!body_side) return;
  const Mat3 r_tared_body = tare_.q_body.toRotationMatrix().transpose();
  e.omega_body_rad_s = r_tared_body * e.omega_body_rad_s;
  e.gyro_bias_rad_s = r_tared_body * e.gyro_bias_rad_s;
  if (e.accel_m_s2) e.accel_m_s2 = Vec3(r_tared_body * *e.accel_m_s2);
  if (e.mag_uT) e.mag_uT = Vec3(r_tared_body * *e.mag_uT);
  if (e.device_q_world_body) e.device_q_world_body = Quat(*e.device_q_world_body * tare_.q_body).normalized();
}

void OutputReference::take(TareMode mode, const Estimate& raw) {
  const Quat q = raw.q_world_body.normalized();
  Quat q_body = mode == TareMode::full ? Quat::Identity() : tare_.q_body;
  if (mode == TareMode::full) {
    // q = R_z(ψ) ⊗ tilt: the tilt is what is left after the yaw.
    const Quat tilt = (elementary_rotation(2, yaw_rad(q)).conjugate() * q).normalized();
    q_body = tilt.conjugate();
  }
  // A heading tare after a full one keeps its body side (the mode stays full).
  const bool keeps_body = mode == TareMode::heading && tare_.mode == TareMode::full;
  const Quat unturned = q_declination_ * q * ((mode == TareMode::full || keeps_body) ? q_body : Quat::Identity());
  tare_.q_world = elementary_rotation(2, std::numbers::pi / 2 - yaw_rad(unturned)).normalized();
  tare_.q_body = (mode == TareMode::full || keeps_body) ? q_body : Quat::Identity();
  tare_.mode = keeps_body ? TareMode::full : mode;
}

void OutputReference::set_tare(const Tare& tare) {
  tare_ = tare;
  tare_.q_world.normalize();
  tare_.q_body.normalize();
}

}  // namespace imud::fusion
