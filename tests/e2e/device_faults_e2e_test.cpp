// Faulty devices against the real imud: a serial device (a pty the test feeds with MAVLink
// HIGHRES_IMU frames, as a USB IMU would) that sends NaN, Inf, huge values and time going backwards
// or frozen in valid frames; one that floods garbage as fast as the pty takes it; one unplugged and
// plugged back in many times. Beside it a replayed 1 kHz device must keep streaming untouched.

#include "imud_process.hpp"
#include "watcher.hpp"

#include "imud/drivers/mavlink/encoder.hpp"
#include "imud/drivers/pseudo_terminal.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <span>
#include <sstream>
#include <thread>

namespace imud::e2e {
namespace {

using fusion::ImuSample;
using Vec3 = Eigen::Vector3d;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::int64_t kStepNs = 5'000'000;  // the faulty device's 200 Hz

/// imud with two devices: "faulty" on the serial port `link`, "steady" replaying a looping 1 kHz file.
/// The watching client is the test's instrument, not a client under test: a deep queue lets it fall
/// behind for a while (a sanitizer build parsing every line on a busy machine) without being dropped.
Running start_two_devices(const std::string& tag, const std::string& link) {
  return Running(tag, {"--config", "@DIR@/imud.toml"},
                 "[clients]\nqueue_limit = 200000\n"
                 "[[device]]\nuri = \"serial:" + link + "?protocol=mavlink\"\nname = \"faulty\"\n" +
                     "[[device]]\nuri = \"replay:@DIR@/motion.csv?loop=1\"\nname = \"steady\"\n");
}

ImuSample good_sample(std::int64_t t_ns) {
  ImuSample s;
  s.timestamp_ns = t_ns;
  s.gyro_rad_s = Vec3(0.01, -0.02, 0.3);
  s.accel_m_s2 = Vec3(0.1, 0.2, 9.8);
  s.mag_uT = Vec3(20, 0, -40);
  return s;
}

/// A pty standing in for a USB serial IMU, at `link`.
struct PtyImu {
  drivers::PseudoTerminal pty;
  std::uint8_t seq = 0;
  explicit PtyImu(const std::string& link) { pty.create_link(link); }
  bool send(const ImuSample& s) { return pty.write(drivers::mavlink::encode_highres_imu(s, {seq++, 1, 1})); }
};

long cpu_ticks(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream fields(text.substr(text.rfind(')') + 2));
  std::string f;
  long utime = 0, stime = 0;
  for (int i = 3; fields >> f; ++i) {  // field 3 is the state; 14 utime, 15 stime
    if (i == 14) utime = std::stol(f);
    if (i == 15) stime = std::stol(f);
  }
  return utime + stime;
}

TEST(DeviceFaultsE2e, BadValuesInValidFramesAreDroppedAndCountedNeverPublished) {
  ScratchDir link_dir("faults-link");
  PtyImu device(link_dir.file("imu"));  // plugged in before imud starts
  Running r = start_two_devices("faults", link_dir.file("imu"));
  ASSERT_NE(r.port, 0) << r.imud->log();
  Watcher w(r.port);
  ASSERT_TRUE(w.wait([&] { return w.att_t_ns["steady"].size() > 10; }, 60s)) << r.imud->log();

  // 600 samples at 200 Hz. Every tenth group: NaN gyro, Inf accelerometer, a huge rate, Inf
  // magnetometer, time backwards, a repeated time; and a stretch where the device clock is frozen.
  // The expected outcome, worked out here from the rules: the MAVLink driver rejects a frame with a
  // non-finite value in a field it marks valid (a bad frame, counted); the tracker drops a rate
  // beyond any sensor and a time not after the last accepted one.
  std::vector<std::int64_t> expected;  // device times that must come out as estimates, in order
  std::int64_t last_accepted = std::numeric_limits<std::int64_t>::min();
  for (int k = 0; k < 600; ++k) {
    const std::int64_t t = (k + 1) * kStepNs;
    ImuSample s = good_sample(t);
    switch (k % 10) {
      case 3: s.gyro_rad_s.y() = kNaN; break;
      case 4: s.accel_m_s2->x() = kInf; break;
      case 5: s.gyro_rad_s.x() = 1e30; break;
      case 6: s.mag_uT->z() = -kInf; break;
      case 7: s.timestamp_ns = std::max<std::int64_t>(0, t - 40 * kStepNs); break;  // backwards
      case 8: s.timestamp_ns = last_accepted; break;                                // the same time again
      default: break;
    }
    if (k >= 300 && k < 350) s.timestamp_ns = 300 * kStepNs;  // frozen clock
    s.timestamp_ns = s.timestamp_ns / 1000 * 1000;            // the wire carries microseconds
    const bool finite = s.gyro_rad_s.allFinite() && s.accel_m_s2->allFinite() && s.mag_uT->allFinite();
    const bool plausible = s.gyro_rad_s.cwiseAbs().maxCoeff() < 1e3;
    if (finite && plausible && s.timestamp_ns > last_accepted) {
      expected.push_back(s.timestamp_ns);
      last_accepted = s.timestamp_ns;
    }
    ASSERT_TRUE(device.send(s));
    std::this_thread::sleep_for(std::chrono::nanoseconds(kStepNs));
  }
  ASSERT_TRUE(w.wait([&] { return w.att_t_ns["faulty"].size() >= expected.size(); }, 30s))
      << w.att_t_ns["faulty"].size() << " of " << expected.size() << "\n" << r.imud->log();
  std::this_thread::sleep_for(200ms);  // anything more would be published by now
  w.stop();

  EXPECT_EQ(w.att_t_ns["faulty"], expected) << "estimates for exactly the samples the rules accept";
  EXPECT_EQ(w.bad_lines, 0) << "no NaN, null or non-unit quaternion reached a client";
  EXPECT_GT(w.att_t_ns["steady"].size(), 2000u);
  EXPECT_EQ(gaps_in(w.att_t_ns["steady"]), 0) << "the other device lost reports";
  const std::string log = r.imud->log();
  EXPECT_NE(log.find("faulty: "), std::string::npos);
  EXPECT_NE(log.find("samples dropped so far"), std::string::npos) << log;
  EXPECT_NE(log.find("bad frames so far"), std::string::npos) << log;
}

TEST(DeviceFaultsE2e, DeviceClockThatRestartsKeepsStreaming) {
  // A flight controller an hour after boot reboots while the link stays up (issue 16, item 5): its
  // time_usec starts again near 0, which imud dropped as "time backwards" for an hour. Later one
  // valid frame claims a time eleven days ahead, which made every later frame "backwards" until the
  // port was reopened. Each is a restart of the device clock: every frame still gives an estimate,
  // the time line keeps increasing, and each jump is said once in the log and in the ATT flags.
  ScratchDir link_dir("restart-link");
  PtyImu device(link_dir.file("imu"));
  Running r = start_two_devices("restart", link_dir.file("imu"));
  ASSERT_NE(r.port, 0) << r.imud->log();
  Watcher w(r.port);
  ASSERT_TRUE(w.wait([&] { return w.att_t_ns["steady"].size() > 10; }, 60s)) << r.imud->log();

  std::size_t sent = 0;
  const auto send_run = [&](std::int64_t from_ns, int count) {
    for (int k = 0; k < count; ++k) {
      ASSERT_TRUE(device.send(good_sample(from_ns + k * kStepNs)));
      ++sent;
      std::this_thread::sleep_for(std::chrono::nanoseconds(kStepNs));
    }
  };
  constexpr std::int64_t kS = 1'000'000'000;
  send_run(3600 * kS, 200);                         // an hour after boot
  std::this_thread::sleep_for(500ms);               // rebooting
  send_run(800'000'000, 200);                       // counting from boot again
  send_run(11 * 24 * 3600 * kS, 1);                 // one frame far in the future
  send_run(800'000'000 + 201 * kStepNs, 200);       // and the real clock again
  ASSERT_TRUE(w.wait([&] { return w.att_t_ns["faulty"].size() >= sent; }, 30s))
      << w.att_t_ns["faulty"].size() << " of " << sent << "\n" << r.imud->log();
  std::this_thread::sleep_for(200ms);
  w.stop();

  EXPECT_EQ(w.att_t_ns["faulty"].size(), sent) << "an estimate for every frame";
  EXPECT_TRUE(strictly_increasing(w.att_t_ns["faulty"]));
  EXPECT_EQ(w.clock_restarts["faulty"], 3) << "the reboot, the future frame, the return from it";
  const std::string log = r.imud->log();
  std::size_t jumps_logged = 0;
  for (auto at = log.find("device clock jumped"); at != std::string::npos; at = log.find("device clock jumped", at + 1))
    ++jumps_logged;
  EXPECT_EQ(jumps_logged, 3u) << log;
  EXPECT_NE(log.find("device clock jumped back by 3600."), std::string::npos) << log;
  EXPECT_NE(log.find("device clock jumped forward"), std::string::npos) << log;
  EXPECT_EQ(log.find("time backwards"), std::string::npos) << "nothing dropped\n" << log;
  EXPECT_EQ(w.bad_lines, 0);
  EXPECT_EQ(gaps_in(w.att_t_ns["steady"]), 0) << "the other device lost reports";
}

TEST(DeviceFaultsE2e, GarbageFloodIsAbsorbedFramesInItAreStillDecoded) {
  ScratchDir link_dir("flood-link");
  PtyImu device(link_dir.file("imu"));
  Running r = start_two_devices("flood", link_dir.file("imu"));
  ASSERT_NE(r.port, 0) << r.imud->log();
  Watcher w(r.port);
  ASSERT_TRUE(w.wait([&] { return w.att_t_ns["steady"].size() > 10; }, 60s)) << r.imud->log();

  // As fast as the pty takes it, for 3 s: 4 KiB of random bytes, then one valid frame. A real
  // UART cannot go faster than its baud rate; a pty has none, so this is more than any device.
  // When the pty is full the writer waits 0.1 ms rather than spin: the test is about imud's
  // reading, and a spinning writer would take the core imud's other threads need.
  std::mt19937 rng(5);
  std::vector<std::uint8_t> random_bytes(1 << 20);
  for (auto& b : random_bytes) b = static_cast<std::uint8_t>(rng());
  std::size_t random_at = 0;
  long frames_written = 0;
  std::uint64_t bytes_offered = 0;
  const long cpu_before = cpu_ticks(r.imud->pid());
  const auto start = std::chrono::steady_clock::now();
  for (std::int64_t t = kStepNs; std::chrono::steady_clock::now() - start < 3s; t += kStepNs) {
    const std::span<const std::uint8_t> garbage(random_bytes.data() + random_at, 4096);
    random_at = (random_at + 4099) % (random_bytes.size() - 4096);
    bool taken = device.pty.write(garbage);
    if (device.send(good_sample(t)))
      ++frames_written;
    else
      taken = false;
    bytes_offered += garbage.size() + 60;
    if (!taken) std::this_thread::sleep_for(100us);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const long cpu_used = cpu_ticks(r.imud->pid()) - cpu_before;
  // Everything the pty took is decoded by now or soon; the steady device streams on after the flood.
  std::size_t steady_after_flood;
  {
    std::lock_guard lock(w.mutex);
    steady_after_flood = w.att_t_ns["steady"].size();
  }
  ASSERT_TRUE(w.wait([&] { return static_cast<long>(w.att_t_ns["faulty"].size()) >= frames_written * 9 / 10; }, 30s))
      << w.att_t_ns["faulty"].size() << " of " << frames_written << "\n" << r.imud->log();
  ASSERT_TRUE(w.wait([&] { return w.att_t_ns["steady"].size() > steady_after_flood + 500; }, 30s)) << r.imud->log();
  std::this_thread::sleep_for(200ms);
  w.stop();

  const auto& faulty = w.att_t_ns["faulty"];
  std::printf("flood: %.1f MB/s offered, %.1f MB/s taken by the pty, %ld frames written whole, %zu estimates, "
              "imud CPU %.0f%%\n",
              static_cast<double>(bytes_offered) / seconds / 1e6,
              static_cast<double>(bytes_offered - device.pty.dropped_bytes()) / seconds / 1e6, frames_written,
              faulty.size(), 100.0 * static_cast<double>(cpu_used) / static_cast<double>(sysconf(_SC_CLK_TCK)) / seconds);
  EXPECT_TRUE(strictly_increasing(faulty));
  // A frame can be lost where the garbage before it looked like the start of a frame; not more.
  EXPECT_GE(static_cast<long>(faulty.size()), frames_written * 9 / 10);
  EXPECT_EQ(w.bad_lines, 0);
  EXPECT_EQ(gaps_in(w.att_t_ns["steady"]), 0) << "the other device lost reports";
}

TEST(DeviceFaultsE2e, UnpluggedAndPluggedBackManyTimesEachIsAnnouncedTimeGoesOn) {
  ScratchDir link_dir("replug-link");
  Running r = start_two_devices("replug", link_dir.file("imu"));  // not plugged in yet
  ASSERT_NE(r.port, 0) << r.imud->log();
  Watcher w(r.port);
  ASSERT_TRUE(w.wait([&] { return w.att_t_ns["steady"].size() > 10; }, 60s)) << r.imud->log();

  constexpr int kCycles = 8;
  for (int cycle = 0; cycle < kCycles; ++cycle) {
    {
      // Plugged in: a device whose clock starts from zero at every power-up.
      PtyImu device(link_dir.file("imu"));
      std::size_t before;
      {
        std::lock_guard lock(w.mutex);
        before = w.att_t_ns["faulty"].size();
      }
      std::int64_t t = 0;
      const bool streamed = w.wait(
          [&] {
            for (int i = 0; i < 4; ++i) device.send(good_sample(t += kStepNs));
            return w.att_t_ns["faulty"].size() >= before + 20;
          },
          30s);
      ASSERT_TRUE(streamed) << "cycle " << cycle << "\n" << r.imud->log();
    }  // unplugged: the pty closes
    ASSERT_TRUE(w.wait(
        [&] {
          const auto& d = w.devices["faulty"];
          return !d.empty() && d.back()["activated"] == 0;
        },
        30s))
        << "cycle " << cycle << ": no DEVICE gone\n" << r.imud->log();
  }
  std::this_thread::sleep_for(200ms);
  w.stop();

  // Each session announced once as active and once as gone, in turn.
  const auto& announced = w.devices["faulty"];
  int active = 0, gone = 0;
  for (std::size_t i = 0; i < announced.size(); ++i) {
    const bool is_active = announced[i]["activated"].is_string();
    (is_active ? active : gone)++;
    if (i > 0) {
      EXPECT_NE(is_active, announced[i - 1]["activated"].is_string()) << "announcement " << i;
    }
  }
  EXPECT_EQ(active, kCycles);
  EXPECT_EQ(gone, kCycles);
  EXPECT_TRUE(strictly_increasing(w.att_t_ns["faulty"])) << "time went backwards across a replug";
  EXPECT_EQ(gaps_in(w.att_t_ns["steady"]), 0) << "the other device lost reports";
  EXPECT_EQ(w.bad_lines, 0);
}

}  // namespace
}  // namespace imud::e2e
