#include "vectornav/binary.hpp"

#include "imud/drivers/byte_order.hpp"
#include "imud/drivers/ned_frd.hpp"
#include "vectornav/decoder.hpp"

#include <Eigen/Geometry>

#include <bit>
#include <cmath>
#include <cstdio>

namespace imud::drivers::vectornav {

namespace {

constexpr std::uint8_t kGroupExtension = 0x80;

/// The bits of group `g`'s word that have a known size (never bit 15, the extension to fields 16–30).
std::uint16_t known_bits(std::size_t g) {
  std::uint16_t bits = 0;
  for (std::size_t b = 0; b < kFieldBytes[g].size(); ++b)
    if (kFieldBytes[g][b] != 0) bits = static_cast<std::uint16_t>(bits | (1U << b));
  return bits;
}

/// n little-endian float32 values at `at`, as doubles; false if one is not finite.
template <int N>
bool read_floats(std::span<const std::uint8_t> b, std::size_t at, Eigen::Matrix<double, N, 1>& out) {
  for (int i = 0; i < N; ++i) {
    out[i] = read_f32_le(b, at + 4 * static_cast<std::size_t>(i));
    if (!std::isfinite(out[i])) return false;
  }
  return true;
}

/// The readings a packet may carry twice (group 1 and group 3/5) or in two kinds: the compensated
/// one is used where both are sent (as $VNYMR's), the uncompensated one otherwise.
struct Readings {
  std::optional<Eigen::Vector3d> gyro, gyro_uncomp, accel, accel_uncomp, mag, mag_uncomp;
  std::optional<Eigen::Vector4d> q_enu_flu, ypr_q_enu_flu;
};

/// The sensor's x forward, y right, z down (UM001 §"Coordinate System": the body frame; NED the
/// world) as FLU: (x, −y, −z), imud/drivers/ned_frd.hpp.
Eigen::Vector3d flu(const Eigen::Vector3d& frd) { return flu_from_frd(frd); }

/// Reads field `bit` of group `g` at payload[at…]; false for a value that is not finite.
bool read_field(std::size_t g, int bit, std::span<const std::uint8_t> p, std::size_t at, Readings& r,
                Message& m) {
  Eigen::Vector3d v;
  Eigen::Vector4d q;
  using namespace field;
  const auto vector3 = [&](std::optional<Eigen::Vector3d>& out, double scale) {
    if (!read_floats<3>(p, at, v)) return false;
    out = flu(v) * scale;
    return true;
  };
  const auto quaternion = [&]() {
    // [x, y, z, w]: "the last term is the scalar value", "the body frame with respect to the local
    // North East Down (NED) frame" (UM001 §4.4.4, §4.7.3): q_ned_frd, the same rotation as the
    // yaw, pitch, roll of §4.4.3 (a 3-2-1 sequence from NED to the body).
    if (!read_floats<4>(p, at, q)) return false;
    if (q.norm() > 0.5) r.q_enu_flu = enu_flu_from_ned_frd(Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized());
    return true;  // a zero quaternion (no attitude solution yet) leaves the sample without one
  };
  const auto yaw_pitch_roll = [&]() {
    if (!read_floats<3>(p, at, v)) return false;
    r.ypr_q_enu_flu = enu_flu_from_ypr_deg(v[0], v[1], v[2]);
    return true;
  };
  if (g == kCommon || g == kTime) {
    if (bit == kTimeStartup) {
      m.time_startup_ns = read_u64_le(p, at);
      return true;
    }
  }
  if (g == kCommon) {
    switch (bit) {
      case kYawPitchRoll: return yaw_pitch_roll();
      case kQuaternion: return quaternion();
      case kAngularRate: return vector3(r.gyro, 1.0);  // rad/s, bias-compensated (§4.4.5)
      case kAccel: return vector3(r.accel, 1.0);       // m/s², with gravity (§4.4.6)
      case kImuUncomp:  // accel m/s², then rate rad/s (§4.4.7; the programming library reads them so)
        if (!vector3(r.accel_uncomp, 1.0)) return false;
        at += 12;
        return vector3(r.gyro_uncomp, 1.0);
      case kMagPres: return vector3(r.mag, kUtPerGauss);  // then temperature and pressure, not read
      default: break;
    }
  } else if (g == kImu) {
    switch (bit) {
      case kUncompMag: return vector3(r.mag_uncomp, kUtPerGauss);
      case kUncompAccel: return vector3(r.accel_uncomp, 1.0);
      case kUncompGyro: return vector3(r.gyro_uncomp, 1.0);
      case kImuMag: return vector3(r.mag, kUtPerGauss);
      case kImuAccel: return vector3(r.accel, 1.0);
      case kImuAngularRate: return vector3(r.gyro, 1.0);
      default: break;
    }
  } else if (g == kAttitude) {
    if (bit == kAttYawPitchRoll) return yaw_pitch_roll();
    if (bit == kAttQuaternion) return quaternion();
  }
  m.skipped_fields.push_back(static_cast<std::uint16_t>(g << 8 | static_cast<unsigned>(bit)));
  return true;
}

constexpr std::array<std::array<const char*, 15>, kGroups> kFieldNames = {{
    {"TimeStartup", "TimeGps", "TimeSyncIn", "YawPitchRoll", "Quaternion", "AngularRate", "Position", "Velocity",
     "Accel", "Imu", "MagPres", "DeltaTheta", "InsStatus", "SyncInCnt", "TimeGpsPps"},
    {"TimeStartup", "TimeGps", "GpsTow", "GpsWeek", "TimeSyncIn", "TimeGpsPps", "TimeUtc", "SyncInCnt", "SyncOutCnt",
     "TimeStatus", "", "", "", "", ""},
    {"ImuStatus", "UncompMag", "UncompAccel", "UncompGyro", "Temp", "Pres", "DeltaTheta", "DeltaVel", "Mag", "Accel",
     "AngularRate", "SensSat", "Raw", "", ""},
    {"Utc", "Tow", "Week", "NumSats", "Fix", "PosLla", "PosEcef", "VelNed", "VelEcef", "PosU", "VelU", "TimeU", "", "",
     ""},
    {"VpeStatus", "YawPitchRoll", "Quaternion", "DCM", "MagNed", "AccelNed", "LinearAccelBody", "LinearAccelNed",
     "YprU", "", "", "", "", "", ""},
    {"InsStatus", "PosLla", "PosEcef", "VelBody", "VelNed", "VelEcef", "MagEcef", "AccelEcef", "LinearAccelEcef", "PosU",
     "VelU", "StateLla", "StateEcef", "", ""},
    {"Utc", "Tow", "Week", "NumSats", "Fix", "PosLla", "PosEcef", "VelNed", "VelEcef", "PosU", "VelU", "TimeU", "", "",
     ""},
}};

}  // namespace

LayoutResult binary_layout(std::span<const std::uint8_t> bytes) {
  LayoutResult r;
  if (bytes.size() < 2) return r;
  char seen[96];
  BinaryLayout& l = r.layout;
  l.groups = bytes[1];
  if (l.groups == 0 || (l.groups & kGroupExtension) != 0) {
    std::snprintf(seen, sizeof seen, "groups 0x%02X: %s", l.groups,
                  l.groups == 0 ? "no group" : "groups 8 on (the extension bit) unknown");
    r.status = LayoutResult::Status::unknown;
    r.unknown = seen;
    return r;
  }
  const auto words = static_cast<std::size_t>(std::popcount(l.groups));
  l.header_bytes = 2 + 2 * words;
  if (bytes.size() < l.header_bytes) return r;
  std::size_t at = 2;
  for (std::size_t g = 0; g < kGroups; ++g) {
    if ((l.groups & (1U << g)) == 0) continue;
    const std::uint16_t word = read_u16_le(bytes, at);
    at += 2;
    l.fields[g] = word;
    const std::uint16_t unknown = static_cast<std::uint16_t>(word & ~known_bits(g));
    if (word == 0 || unknown != 0) {
      r.status = LayoutResult::Status::unknown;
      if (word == 0) std::snprintf(seen, sizeof seen, "groups 0x%02X: group %zu without fields", l.groups, g + 1);
      else std::snprintf(seen, sizeof seen, "groups 0x%02X: group %zu fields 0x%04X, bits 0x%04X of unknown size",
                         l.groups, g + 1, word, unknown);
      r.unknown = seen;
      return r;
    }
    for (std::size_t b = 0; b < 15; ++b)
      if (word & (1U << b)) l.payload_bytes += kFieldBytes[g][b];
  }
  r.status = LayoutResult::Status::ok;
  return r;
}

std::string describe_groups(const BinaryLayout& layout) {
  char text[80];
  int n = std::snprintf(text, sizeof text, "groups 0x%02X fields", layout.groups);
  for (std::size_t g = 0; g < kGroups; ++g)
    if ((layout.groups & (1U << g)) && n > 0 && static_cast<std::size_t>(n) < sizeof text)
      n += std::snprintf(text + n, sizeof text - static_cast<std::size_t>(n), " 0x%04X", layout.fields[g]);
  return text;
}

Decoded<Message> decode_binary(std::span<const std::uint8_t> packet) {
  if (packet.empty() || packet[0] != kBinarySync) return DecodeError::bad_start;
  const LayoutResult lr = binary_layout(packet);
  if (lr.status == LayoutResult::Status::need_more) return DecodeError::truncated;
  if (lr.status == LayoutResult::Status::unknown) return DecodeError::malformed;
  const BinaryLayout& l = lr.layout;
  if (packet.size() < l.total()) return DecodeError::truncated;
  if (packet.size() > l.total()) return DecodeError::oversized;
  if (crc16(packet.subspan(1)) != 0) return DecodeError::bad_checksum;
  const auto payload = packet.subspan(l.header_bytes, l.payload_bytes);
  Message m;
  m.header = "binary";
  Readings r;
  std::size_t at = 0;
  for (std::size_t g = 0; g < kGroups; ++g) {
    for (int b = 0; b < 15; ++b) {
      if ((l.fields[g] & (1U << b)) == 0) continue;
      if (!read_field(g, b, payload, at, r, m)) return DecodeError::non_finite;
      at += kFieldBytes[g][static_cast<std::size_t>(b)];
    }
  }
  m.gyro_rad_s = r.gyro ? r.gyro : r.gyro_uncomp;
  m.accel_m_s2 = r.accel ? r.accel : r.accel_uncomp;
  m.mag_uT = r.mag ? r.mag : r.mag_uncomp;
  m.device_q_enu_flu_wxyz = r.q_enu_flu ? r.q_enu_flu : r.ypr_q_enu_flu;
  return m;
}

std::string field_name(int group_index, int bit) {
  const char* name = "";
  if (group_index >= 0 && static_cast<std::size_t>(group_index) < kGroups && bit >= 0 && bit < 15)
    name = kFieldNames[static_cast<std::size_t>(group_index)][static_cast<std::size_t>(bit)];
  char text[64];
  std::snprintf(text, sizeof text, "group %d field %d%s%s%s", group_index + 1, bit, *name ? " (" : "", name,
                *name ? ")" : "");
  return text;
}

}  // namespace imud::drivers::vectornav
