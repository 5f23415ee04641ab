// A 4 Hz stream from a real autopilot log, fused by the daemon's tracker and held against the
// autopilot's own attitude. tests/data/real/mavlink/arduplane_sitl_vtol.tlog (ArduPlane SITL, a VTOL
// flight; README there for its source) carries ArduPilot's RAW_IMU at about 4 Hz and its own
// ATTITUDE messages. The reference is read here by hand, from the MAVLink serialization guide and
// common.xml (v1 frame: 0xFE, len, seq, sysid, compid, msgid, payload, CRC-16/MCRF4XX with
// CRC_EXTRA 39; ATTITUDE = u32 time_boot_ms, f32 roll, pitch, yaw [rad], NED/FRD), sharing no code
// with imud's decoders.
//
// What it guards: with a fixed 0.1 s gap threshold every 0.25 s step was a gap, the tracker stayed
// `initializing` for the whole log and never corrected anything. The bounds are the measured figures
// with a margin, not ideals: at 4 Hz a gyro cannot follow a VTOL's transitions, and in a fixed-wing's
// coordinated turn gravity is not observable from the accelerometer, so tens of degrees of error in
// the aggressive phases are the physics of this input, not a defect to tune away. On the ground (the
// first and last 25 s) the autopilot and imud must agree to a few degrees.

#include "imud/drivers/device_uri.hpp"
#include "imud/drivers/open_source.hpp"
#include "imud/fusion/estimate.hpp"
#include "imud/fusion/tracker.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <numbers>
#include <vector>

namespace imud::serial_test {
namespace {

struct Attitude {
  double t_s, roll_rad, pitch_rad;
};

std::uint16_t crc_x25(const std::uint8_t* data, std::size_t n, std::uint16_t crc = 0xFFFF) {
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t tmp = static_cast<std::uint8_t>(data[i] ^ (crc & 0xFF));
    tmp = static_cast<std::uint8_t>(tmp ^ (tmp << 4));
    crc = static_cast<std::uint16_t>((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4));
  }
  return crc;
}

float le_float(const std::uint8_t* p) {
  float f;
  std::memcpy(&f, p, 4);  // x86 and every Debian target imud builds on are little-endian
  return f;
}

/// ATTITUDE (id 30) of every v1 record in the tlog whose CRC checks.
std::vector<Attitude> autopilot_attitude(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> b((std::istreambuf_iterator<char>(in)), {});
  std::vector<Attitude> out;
  std::size_t i = 0;
  while (i + 8 + 8 <= b.size()) {
    const std::uint8_t* f = &b[i + 8];  // after the 8-byte big-endian receive time
    if (f[0] != 0xFE) break;            // this log is MAVLink v1 throughout
    const std::size_t len = f[1];
    if (i + 8 + 6 + len + 2 > b.size()) break;
    if (f[5] == 30 && len >= 16) {
      std::uint16_t crc = crc_x25(f + 1, 5 + len);
      const std::uint8_t extra = 39;
      crc = crc_x25(&extra, 1, crc);
      if (crc == (f[6 + len] | f[7 + len] << 8)) {
        const std::uint32_t ms = f[6] | f[7] << 8 | f[8] << 16 | static_cast<std::uint32_t>(f[9]) << 24;
        out.push_back({ms / 1000.0, le_float(f + 10), le_float(f + 14)});
      }
    }
    i += 8 + 6 + len + 2;
  }
  return out;
}

double rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return v.empty() ? NAN : std::sqrt(s / static_cast<double>(v.size()));
}

TEST(ArduPlaneAttitude, FourHertzStreamInitialisesAndRollPitchTrackTheAutopilot) {
  std::string path = IMUD_SOURCE_DIR;
  path += "/tests/data/real/mavlink/arduplane_sitl_vtol.tlog";
  const auto reference = autopilot_attitude(path);
  ASSERT_GT(reference.size(), 800u);

  std::string uri = "replay:";
  uri += path;
  uri += "?speed=max";
  auto source = drivers::open_source(drivers::parse_device_uri(uri));
  fusion::Tracker tracker(fusion::TrackerConfig{});
  std::vector<double> roll_err_deg, pitch_err_deg, ground_roll_err_deg, ground_pitch_err_deg;
  std::size_t estimates = 0, initializing = 0;
  const double first_s = reference.front().t_s, last_s = reference.back().t_s;
  fusion::ImuSample s;
  while (true) {
    const auto status = source->read(s, std::chrono::milliseconds(100));
    if (status == drivers::ReadStatus::end) break;
    if (status != drivers::ReadStatus::sample) continue;
    const auto e = tracker.update(s);
    if (!e) continue;
    ++estimates;
    if (e->status & fusion::kStatusInitializing) ++initializing;
    const double t = static_cast<double>(e->timestamp_ns) * 1e-9;
    const auto next = std::lower_bound(reference.begin(), reference.end(), t,
                                       [](const Attitude& a, double x) { return a.t_s < x; });
    if (next == reference.begin() || next == reference.end()) continue;
    const Attitude& a = *(next - 1);
    const Attitude& b = *next;
    const double w = b.t_s > a.t_s ? (t - a.t_s) / (b.t_s - a.t_s) : 0.0;
    const double roll_ref = a.roll_rad + w * (b.roll_rad - a.roll_rad);
    const double pitch_ref = a.pitch_rad + w * (b.pitch_rad - a.pitch_rad);
    // q_world_body in ENU with body FLU: roll is the aerospace roll; the angle about the body's
    // left axis is minus the aerospace (nose-up) pitch.
    const auto& q = e->q_world_body;
    const double roll = std::atan2(2 * (q.w() * q.x() + q.y() * q.z()), 1 - 2 * (q.x() * q.x() + q.y() * q.y()));
    const double pitch = -std::asin(std::clamp(2 * (q.w() * q.y() - q.z() * q.x()), -1.0, 1.0));
    const double deg = 180.0 / std::numbers::pi;
    roll_err_deg.push_back((roll - roll_ref) * deg);
    pitch_err_deg.push_back((pitch - pitch_ref) * deg);
    if (t < first_s + 25 || t > last_s - 25) {
      ground_roll_err_deg.push_back(roll_err_deg.back());
      ground_pitch_err_deg.push_back(pitch_err_deg.back());
    }
  }
  const auto& c = tracker.counters();
  std::printf("estimates %zu (initializing %zu), gaps %llu; roll/pitch RMS against ATTITUDE: whole log "
              "%.2f / %.2f deg, on the ground %.2f / %.2f deg (%zu estimates)\n",
              estimates, initializing, static_cast<unsigned long long>(c.gaps), rms(roll_err_deg),
              rms(pitch_err_deg), rms(ground_roll_err_deg), rms(ground_pitch_err_deg),
              ground_roll_err_deg.size());
  EXPECT_GT(estimates, 780u);
  EXPECT_LT(initializing, 20u);  // the start-up phase only: 5 s at 4 Hz
  EXPECT_LT(c.gaps, 10u);        // the log's own holes, not every step
  EXPECT_GT(ground_roll_err_deg.size(), 120u);
  EXPECT_LT(rms(ground_roll_err_deg), 3.0);
  EXPECT_LT(rms(ground_pitch_err_deg), 3.0);
  EXPECT_LT(rms(roll_err_deg), 16.0);
  EXPECT_LT(rms(pitch_err_deg), 16.0);
}

}  // namespace
}  // namespace imud::serial_test
