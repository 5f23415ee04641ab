// imuctl's client commands against the real imud: `dump` prints the JSON stream and `-n N` stops
// after N objects; `watch`, run in a tmux pane, shows the device and its quaternion, and reconnects
// when imud restarts. And `fuse --latency`, which needs no daemon.

#include "imud_process.hpp"

#include "imud/formats/tum_trajectory.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <thread>

namespace imud::e2e {
namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(ImuctlE2e, DumpPrintsJsonLinesAndStopsAfterN) {
  ScratchDir dir("dump");
  ImudProcess imud({"--device", "sim:turntable", "--listen", "127.0.0.1:0"}, dir.file("imud.log"));
  const auto port = imud.wait_for_port();
  ASSERT_NE(port, 0) << imud.log();

  // stdout only: imuctl's own messages (none expected) would go to the same file otherwise.
  ImudProcess dump(imuctl_binary(), {"dump", "127.0.0.1:" + std::to_string(port), "-n", "25", "--timing"},
                   dir.file("dump.out"));
  ASSERT_EQ(dump.wait_exit(120s), 0) << read_text(dir.file("dump.out"));
  const auto lines = lines_of(read_text(dir.file("dump.out")));
  ASSERT_EQ(lines.size(), 25u) << read_text(dir.file("dump.out"));
  std::vector<std::string> classes;
  for (const auto& line : lines) {
    const json j = json::parse(line, nullptr, false);
    ASSERT_TRUE(j.is_object()) << line;
    classes.push_back(j.value("class", ""));
  }
  EXPECT_EQ(classes[0], "VERSION");
  EXPECT_EQ(classes[1], "DEVICES");
  EXPECT_EQ(classes[2], "WATCH");
  for (std::size_t i = 3; i < classes.size(); ++i) {
    EXPECT_EQ(classes[i], "ATT") << lines[i];
    EXPECT_TRUE(json::parse(lines[i]).contains("imud_t_in_ns")) << lines[i];
  }
}

TEST(ImuctlE2e, FuseLatencyPredictsTheOrientationAheadByTheRate) {
  // A turn about the vertical at a constant 1 rad/s, 200 Hz, gravity along body z throughout: the
  // layered filter's estimate is then the integrated turn, and with a latency of τ the published
  // orientation must be that estimate turned a further ω τ = 0.02 rad about body z.
  ScratchDir dir("fuse_latency");
  std::ostringstream csv;
  csv << "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
         "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";
  for (int i = 0; i < 800; ++i) csv << i * 5'000'000LL << ",0,0,1,0,0,9.81\n";
  write_text(dir.file("turn.csv"), csv.str());
  const auto fuse = [&](const std::vector<std::string>& extra, const std::string& out) {
    std::vector<std::string> args{"fuse", dir.file("turn.csv"), "--out", dir.file(out)};
    args.insert(args.end(), extra.begin(), extra.end());
    ImudProcess p(imuctl_binary(), args, dir.file(out + ".log"));
    return p.wait_exit(60s);
  };
  ASSERT_EQ(fuse({}, "plain.tum"), 0) << read_text(dir.file("plain.tum.log"));
  ASSERT_EQ(fuse({"--latency", "0.02"}, "ahead.tum"), 0) << read_text(dir.file("ahead.tum.log"));
  const auto plain = formats::read_tum_file(dir.file("plain.tum"));
  const auto ahead = formats::read_tum_file(dir.file("ahead.tum"));
  ASSERT_EQ(plain.size(), 800u);
  ASSERT_EQ(ahead.size(), plain.size());
  for (std::size_t k = 0; k < plain.size(); k += 50) {
    ASSERT_EQ(ahead[k].timestamp_ns, plain[k].timestamp_ns);
    const fusion::Quat step = plain[k].q_world_body.conjugate() * ahead[k].q_world_body;
    const Eigen::AngleAxisd turn(step);
    EXPECT_NEAR(turn.angle(), 0.02, 1e-4) << k;
    EXPECT_GT(std::abs(turn.axis().z()), 1.0 - 1e-6) << k;
    EXPECT_GT(turn.axis().z() * turn.angle(), 0.0) << k;  // ahead, not behind
  }

  // Out of range, or for a filter without it: refused before anything is read.
  EXPECT_NE(fuse({"--latency", "-0.001"}, "bad.tum"), 0);
  EXPECT_NE(fuse({"--latency", "0.5"}, "bad.tum"), 0);
  EXPECT_EQ(fuse({"--latency", "0.01", "--filter", "gyro"}, "gyro.tum"), 2);
  EXPECT_NE(read_text(dir.file("gyro.tum.log")).find("--latency is a setting of the layered filter"), std::string::npos);
}

/// A private tmux server (its own socket), killed at the end.
class Tmux {
 public:
  explicit Tmux(const std::string& tag) : socket_("imud_e2e_" + tag + "_" + std::to_string(::getpid())) {}
  ~Tmux() { run("kill-server"); }
  static bool available() { return std::system("tmux -V >/dev/null 2>&1") == 0; }
  int run(const std::string& args) const {
    return std::system(("tmux -L " + socket_ + " " + args + " >/dev/null 2>&1").c_str());
  }
  std::string screen() const {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> p(
        ::popen(("tmux -L " + socket_ + " capture-pane -p -t e2e 2>/dev/null").c_str(), "r"), &::pclose);
    std::string out;
    if (!p) return out;
    std::array<char, 4096> buf{};
    while (const std::size_t n = std::fread(buf.data(), 1, buf.size(), p.get())) out.append(buf.data(), n);
    return out;
  }
  /// Waits until `ready(screen)`; returns the last screen seen.
  template <typename Ready>
  std::string wait_until(Ready ready, const std::string& what,
                         std::chrono::milliseconds timeout = 60s) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::string s;
    while (std::chrono::steady_clock::now() < deadline) {
      s = screen();
      if (ready(s)) return s;
      std::this_thread::sleep_for(100ms);
    }
    ADD_FAILURE() << "the screen never showed " << what << "; last screen:\n" << s;
    return s;
  }

 private:
  std::string socket_;
};

bool has(const std::string& screen, const std::string& text) {
  return screen.find(text) != std::string::npos;
}

/// The lines watch draws for one device: from its header line to the blank line after it.
std::string device_section(const std::string& screen, const std::string& path) {
  const auto at = screen.find(path + "  [");
  if (at == std::string::npos) return {};
  return screen.substr(at, screen.find("\n\n", at) - at);
}

/// Connected to `address`, and `path` shows a quaternion.
auto shows_quaternion(const std::string& address, const std::string& path) {
  return [address, path](const std::string& s) {
    return has(s, "imud at " + address + " - connected") && has(device_section(s, path), "q_world_body  w ");
  };
}

TEST(ImuctlE2e, WatchShowsDeviceAndQuaternionAndReconnectsAfterRestart) {
  if (!Tmux::available()) GTEST_SKIP() << "tmux is not installed (scripts/deps.sh installs it)";
  ScratchDir dir("watch");
  auto imud = std::make_unique<ImudProcess>(
      std::vector<std::string>{"--device", "sim:turntable", "--listen", "127.0.0.1:0"},
      dir.file("imud1.log"));
  const auto port = imud->wait_for_port();
  ASSERT_NE(port, 0) << imud->log();
  const std::string address = "127.0.0.1:" + std::to_string(port);

  Tmux tmux("watch");
  ASSERT_EQ(tmux.run("new-session -d -s e2e -x 132 -y 40 '" + imuctl_binary() + " watch " + address + "'"),
            0);
  std::string s =
      tmux.wait_until(shows_quaternion(address, "sim:turntable"), "sim:turntable with a quaternion");
  EXPECT_TRUE(has(device_section(s, "sim:turntable"), "roll ")) << s;
  EXPECT_TRUE(has(device_section(s, "sim:turntable"), "status ")) << s;

  // imud goes away: watch says so and keeps trying.
  imud->signal(SIGTERM);
  ASSERT_EQ(imud->wait_exit(), 0) << imud->log();
  imud.reset();
  tmux.wait_until([](const std::string& screen) { return has(screen, "retrying every second"); }, "a retry");

  // A new imud on the same port, with another device: watch reconnects and shows it.
  imud = std::make_unique<ImudProcess>(
      std::vector<std::string>{"--device", "sim:at-rest", "--listen", address}, dir.file("imud2.log"));
  ASSERT_NE(imud->wait_for_port(), 0) << imud->log();
  tmux.wait_until(shows_quaternion(address, "sim:at-rest"),
                  "sim:at-rest with a quaternion after the restart");
  imud->signal(SIGTERM);
  EXPECT_EQ(imud->wait_exit(), 0) << imud->log();
}

}  // namespace
}  // namespace imud::e2e
