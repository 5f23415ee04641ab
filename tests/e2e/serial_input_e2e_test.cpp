// What imud says and does when a serial port delivers something other than samples, and how fast
// it recognises what real devices send, against the real binary over real ptys:
//   - a stream of MAVLink HEARTBEATs only, and wrong-baud garbage: one log line within a few seconds
//     and `imud_no_samples` in DEVICES, with the rate, what was recognised and a hint;
//   - random bytes as fast as a pty takes them, protocol=auto and protocol=witmotion: no ATT at all;
//   - the real captures of tests/data/real written at the pace of 115200 baud, protocol=auto: the
//     protocol is detected, and the time it takes is printed (a measurement, not a pass mark).

#include "imud_process.hpp"

#include "imud/drivers/pseudo_terminal.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <random>
#include <thread>

namespace imud::e2e {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

/// CRC-16/MCRF4XX bit by bit from its definition (not imud's table-free version).
std::uint16_t crc_x25(const Bytes& data) {
  std::uint16_t crc = 0xFFFF;
  for (const std::uint8_t byte : data) {
    crc = static_cast<std::uint16_t>(crc ^ byte);
    for (int bit = 0; bit < 8; ++bit)
      crc = static_cast<std::uint16_t>((crc & 1U) ? (crc >> 1) ^ 0x8408U : (crc >> 1));
  }
  return crc;
}

/// A MAVLink 2 HEARTBEAT (id 0, CRC_EXTRA 50, 9 bytes: custom_mode, type 1, autopilot 3, base_mode,
/// system_status 4, mavlink_version 3).
Bytes heartbeat(std::uint8_t seq) {
  Bytes f = {0xFD, 9, 0, 0, seq, 1, 1, 0, 0, 0, 0, 0, 0, 0, 1, 3, 0, 4, 3};
  Bytes covered(f.begin() + 1, f.end());
  covered.push_back(50);
  const auto crc = crc_x25(covered);
  f.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  f.push_back(static_cast<std::uint8_t>(crc >> 8));
  return f;
}

Bytes read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

/// The bytes of an imud raw capture, without its header and record framing.
Bytes capture_bytes(const fs::path& p) {
  const Bytes file = read_file(p);
  std::size_t at = 0;
  while (at < file.size() && file[at] != '\n') ++at;
  Bytes out;
  for (++at; at + 12 <= file.size();) {
    std::uint32_t n = 0;
    for (int i = 0; i < 4; ++i) n |= static_cast<std::uint32_t>(file[at + 8 + i]) << (8 * i);
    at += 12;
    out.insert(out.end(), file.begin() + static_cast<std::ptrdiff_t>(at),
               file.begin() + static_cast<std::ptrdiff_t>(at + n));
    at += n;
  }
  return out;
}

/// A pty at `link` fed by `next` (returns the next chunk, or empty to stop) every `period`.
class PtyDevice {
 public:
  PtyDevice(const std::string& link, std::function<Bytes()> next, std::chrono::microseconds period)
      : next_(std::move(next)), period_(period) {
    pty_.create_link(link);
  }
  ~PtyDevice() { stop(); }
  void start() {
    thread_ = std::thread([this] {
      started_ = std::chrono::steady_clock::now();
      auto due = started_;
      while (!stop_) {
        const Bytes chunk = next_();
        if (chunk.empty()) break;
        if (pty_.write(chunk)) written_ += chunk.size();
        if (period_.count() > 0) {
          due += period_;
          std::this_thread::sleep_until(due);
        }
      }
    });
  }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  std::uint64_t written() const { return written_; }
  std::chrono::steady_clock::time_point started() const { return started_; }

 private:
  drivers::PseudoTerminal pty_;
  std::function<Bytes()> next_;
  std::chrono::microseconds period_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> written_{0};
  std::chrono::steady_clock::time_point started_{};
  std::thread thread_;
};

json devices_of(Client& c) {
  c.send("?DEVICES;");
  return c.next_of("DEVICES");
}

/// The first device's imud_no_samples, asked for until it is there (the reader thread logs it, then
/// hands it to the event loop): null after 5 s without.
json no_samples_of(Client& c) {
  for (int i = 0; i < 50; ++i) {
    const json device = devices_of(c)["devices"][0];
    if (device.contains("imud_no_samples")) return device["imud_no_samples"];
    std::this_thread::sleep_for(100ms);
  }
  return {};
}

TEST(SerialInputE2e, HeartbeatsOnlyAreExplainedOnceInTheLogAndInDevices) {
  ScratchDir dir("serial_heartbeats");
  const std::string link = dir.file("ttyFC");
  std::uint8_t seq = 0;
  PtyDevice fc(
      link, [&] { return heartbeat(seq++); },
      std::chrono::milliseconds(100));  // 1 Hz is usual; 10 Hz is quicker
  ImudProcess imud({"--device", "serial:" + link + "?baud=57600&protocol=auto", "--listen", "127.0.0.1:0"},
                   dir.file("imud.log"));
  const auto port = imud.wait_for_port();
  ASSERT_NE(port, 0) << imud.log();
  ASSERT_TRUE(imud.wait_for_log(" open", 30s)) << imud.log();
  fc.start();
  ASSERT_TRUE(imud.wait_for_log("no samples from", 15s)) << imud.log();
  const std::string log = imud.log();
  EXPECT_NE(log.find("protocol mavlink"), std::string::npos) << log;
  EXPECT_NE(log.find("MAVLink 2 HEARTBEAT (0)"), std::string::npos) << log;
  EXPECT_NE(log.find("none with IMU data"), std::string::npos) << log;

  Client c(port);
  const json why = no_samples_of(c);
  ASSERT_TRUE(why.is_object()) << devices_of(c).dump();
  EXPECT_EQ(why["protocol"], "mavlink");
  EXPECT_GT(why["unused"]["MAVLink 2 HEARTBEAT (0)"].get<int>(), 20);  // ≥ 3 s at 10 Hz
  EXPECT_NEAR(why["bytes_per_s"].get<double>(), 21 * 10.0, 40.0);      // 21-byte frames at 10 Hz
  EXPECT_GE(why["seconds"].get<double>(), 3.0);

  std::this_thread::sleep_for(4s);  // said once, not again
  EXPECT_EQ(count_of(imud.log(), "no samples from"), 1U) << imud.log();
  fc.stop();
  imud.signal(SIGTERM);
  EXPECT_EQ(imud.wait_exit(), 0);
}

TEST(SerialInputE2e, WrongBaudGarbageGetsABaudRateHint) {
  ScratchDir dir("serial_wrong_baud");
  const std::string link = dir.file("ttyWit");
  std::mt19937 rng(7);
  PtyDevice garbage(
      link,
      [&] {
        Bytes b(48);
        for (auto& x : b) x = static_cast<std::uint8_t>(rng());
        return b;
      },
      std::chrono::milliseconds(50));  // about 1 kB/s
  ImudProcess imud({"--device", "serial:" + link + "?baud=9600&protocol=auto", "--listen", "127.0.0.1:0"},
                   dir.file("imud.log"));
  const auto port = imud.wait_for_port();
  ASSERT_NE(port, 0) << imud.log();
  ASSERT_TRUE(imud.wait_for_log(" open", 30s)) << imud.log();
  garbage.start();
  ASSERT_TRUE(imud.wait_for_log("no samples from", 15s)) << imud.log();
  EXPECT_NE(imud.log().find("baud rate probably differs"), std::string::npos) << imud.log();
  Client c(port);
  const json why = no_samples_of(c);
  ASSERT_TRUE(why.is_object()) << devices_of(c).dump();
  EXPECT_EQ(why["protocol"], "not detected");
  EXPECT_EQ(why["valid_frames"], 0);
  EXPECT_NE(why["hint"].get<std::string>().find("at 9600 baud"), std::string::npos) << why.dump();
  EXPECT_NEAR(why["bytes_per_s"].get<double>(), 960.0, 300.0);
  garbage.stop();
  imud.signal(SIGTERM);
  EXPECT_EQ(imud.wait_exit(), 0);
}

TEST(SerialInputE2e, RandomBytesAtFullSpeedGiveNoAttitude) {
  ScratchDir dir("serial_noise");
  std::mt19937 rng_auto(20261216), rng_wit(20261217);
  auto noise = [](std::mt19937& rng) {
    return [&rng] {
      Bytes b(4096);
      for (auto& x : b) x = static_cast<std::uint8_t>(rng());
      return b;
    };
  };
  PtyDevice a(dir.file("ttyA"), noise(rng_auto), std::chrono::microseconds(0));
  PtyDevice w(dir.file("ttyW"), noise(rng_wit), std::chrono::microseconds(0));
  ImudProcess imud(
      {"--device", "serial:" + dir.file("ttyA") + "?baud=921600&protocol=auto", "--device",
       "serial:" + dir.file("ttyW") + "?baud=921600&protocol=witmotion", "--listen", "127.0.0.1:0"},
      dir.file("imud.log"));
  const auto port = imud.wait_for_port();
  ASSERT_NE(port, 0) << imud.log();
  ASSERT_TRUE(imud.wait_for_log("ttyW open", 30s)) << imud.log();
  Client c(port);
  c.send("?WATCH={\"enable\":true,\"json\":true};");
  c.next_of("WATCH");
  a.start();
  w.start();
  int att = 0;
  const auto until = std::chrono::steady_clock::now() + 8s;
  while (std::chrono::steady_clock::now() < until) {
    const auto line = c.tcp.read_line(200ms);
    if (line && line->find("\"class\":\"ATT\"") != std::string::npos) ++att;
  }
  a.stop();
  w.stop();
  const double seconds = 8.0;
  std::cout << "noise: " << static_cast<double>(a.written()) / seconds / 1e6 << " MB/s (auto), " << static_cast<double>(w.written()) / seconds / 1e6
            << " MB/s (witmotion), ATT received: " << att << "\n";
  EXPECT_GT(a.written() + w.written(), 1'000'000U);  // MB of noise, as a fast USB link delivers
  EXPECT_EQ(att, 0) << imud.log();
  EXPECT_EQ(imud.log().find("protocol detected"), std::string::npos) << imud.log();
  imud.signal(SIGTERM);
  EXPECT_EQ(imud.wait_exit(), 0);
}

TEST(SerialInputE2e, RealStreamsAreDetectedAndTheTimeToLockIsMeasured) {
  ScratchDir dir("serial_lock");
  const fs::path real = fs::path(IMUD_SOURCE_DIR) / "tests" / "data" / "real";
  struct Stream {
    std::string name, expected;
    Bytes bytes;
  };
  std::vector<Stream> streams = {
      {"px4", "mavlink", read_file(real / "mavlink" / "px4_GH-5.bin")},
      {"ardupilot", "mavlink", read_file(real / "mavlink" / "ardupilot_raw_imu.mavlink")},
      {"wt901ble", "witmotion", {}},
      {"ximu3", "ximu3", capture_bytes(real / "captures" / "ximu3_ascii_30s.raw.bin")},
  };
  const Bytes ble = capture_bytes(real / "captures" / "wt901blecl_packets.raw.bin");
  for (int i = 0; i < 50; ++i) streams[2].bytes.insert(streams[2].bytes.end(), ble.begin(), ble.end());
  std::vector<std::string> args;
  std::vector<std::unique_ptr<PtyDevice>> devices;
  for (auto& s : streams) {
    const std::string link = dir.file("tty_" + s.name);
    auto at = std::make_shared<std::size_t>(0);
    const Bytes* bytes = &s.bytes;
    // 115200 baud: 11520 bytes a second, in reads of 64 bytes every 5.56 ms.
    devices.push_back(std::make_unique<PtyDevice>(
        link,
        [bytes, at] {
          if (*at >= bytes->size()) return Bytes{};
          const auto n = std::min<std::size_t>(64, bytes->size() - *at);
          Bytes chunk(bytes->begin() + static_cast<std::ptrdiff_t>(*at),
                      bytes->begin() + static_cast<std::ptrdiff_t>(*at + n));
          *at += n;
          return chunk;
        },
        std::chrono::microseconds(5556)));
    args.insert(args.end(), {"--device", "serial:" + link + "?baud=115200&protocol=auto"});
  }
  args.insert(args.end(), {"--listen", "127.0.0.1:0"});
  ImudProcess imud(args, dir.file("imud.log"));
  ASSERT_NE(imud.wait_for_port(), 0) << imud.log();
  for (auto& s : streams) ASSERT_TRUE(imud.wait_for_log("tty_" + s.name + " open", 30s)) << imud.log();
  for (auto& d : devices) d->start();
  std::vector<bool> seen(streams.size(), false);
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (std::chrono::steady_clock::now() < deadline &&
         std::find(seen.begin(), seen.end(), false) != seen.end()) {
    const std::string log = imud.log();
    for (std::size_t i = 0; i < streams.size(); ++i) {
      if (seen[i]) continue;
      const std::string marker = "tty_" + streams[i].name + "?baud=115200&protocol=auto: protocol detected: ";
      const auto at = log.find(marker);
      if (at == std::string::npos) continue;
      seen[i] = true;
      const auto ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - devices[i]->started());
      const auto eol = log.find('\n', at);
      std::cout << "time to lock " << streams[i].name << ": ≤ " << ms.count() << " ms ("
                << log.substr(at + marker.size(), eol - at - marker.size()) << ")\n";
      EXPECT_EQ(log.compare(at + marker.size(), streams[i].expected.size(), streams[i].expected), 0) << log;
    }
    std::this_thread::sleep_for(5ms);
  }
  for (std::size_t i = 0; i < streams.size(); ++i)
    EXPECT_TRUE(seen[i]) << streams[i].name << "\n" << imud.log();
  for (auto& d : devices) d->stop();
  imud.signal(SIGTERM);
  EXPECT_EQ(imud.wait_exit(), 0);
}

}  // namespace
}  // namespace imud::e2e
