// Hostile and unlucky input to the real binaries: files that are not files, signals other than
// SIGTERM, numbers far outside anything physical, recordings cut by a full disk, settings that mean
// something other than what they say. Each is refused where it is read with the key, the value and
// the range, or handled so that nothing is lost.

#include "imud_process.hpp"

#include "imud/formats/tum_trajectory.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/stat.h>

#include <cstring>
#include <ctime>
#include <limits>
#include <sstream>

namespace imud::e2e {
namespace {

namespace fs = std::filesystem;

constexpr int kBadOptionExit = 105;  // CLI11's exit code for an option whose value fails its check

/// Runs imuctl with `args` to its end (at most `timeout`); the exit code, nullopt when it did not end.
std::optional<int> run_imuctl(const ScratchDir& dir, const std::vector<std::string>& args, const std::string& log,
                              std::chrono::milliseconds timeout = 60s) {
  ImudProcess p(imuctl_binary(), args, dir.file(log));
  return p.wait_exit(timeout);
}

/// Lines of a recorded file that end in a newline (the one a stop cut short is not).
std::vector<std::string> complete_data_lines(const std::string& path) {
  std::string text = read_text(path);
  text.erase(text.rfind('\n') + 1);
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') out.push_back(line);
  return out;
}

TEST(HostileInputE2e, ReplayOfADeviceOrAFifoIsRefusedAtOnceNamingThePath) {
  ScratchDir dir("notfile");
  const std::string fifo = dir.file("fifo.csv");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& path : {fifo, std::string("/dev/urandom"), std::string("/dev/zero")}) {
    ImudProcess imud({"--device", "replay:" + path, "--listen", "127.0.0.1:0"}, dir.file("imud.log"));
    // Refused before anything starts: it neither reads without end nor waits for a FIFO's writer.
    EXPECT_EQ(imud.wait_exit(20s), 1) << path << "\n" << imud.log();
    EXPECT_NE(imud.log().find(path + " is a "), std::string::npos) << imud.log();
    EXPECT_NE(imud.log().find("not a regular file"), std::string::npos) << imud.log();
  }
  // imuctl's commands that read files, and imud's configuration file.
  EXPECT_EQ(run_imuctl(dir, {"fuse", "/dev/zero", "--out", dir.file("out.tum")}, "fuse.log", 20s), 1);
  EXPECT_NE(read_text(dir.file("fuse.log")).find("/dev/zero: is a character device, not a regular file"),
            std::string::npos)
      << read_text(dir.file("fuse.log"));
  EXPECT_EQ(run_imuctl(dir, {"eval", fifo, fifo}, "eval.log", 20s), 1);
  EXPECT_NE(read_text(dir.file("eval.log")).find("is a FIFO, not a regular file"), std::string::npos)
      << read_text(dir.file("eval.log"));
  EXPECT_NE(run_imuctl(dir, {"sim", "/dev/zero", "--duration", "1"}, "sim.log", 20s), std::optional<int>(0));
  EXPECT_NE(read_text(dir.file("sim.log")).find("not a regular file"), std::string::npos) << read_text(dir.file("sim.log"));
  ImudProcess config({"--config", "/dev/zero"}, dir.file("config.log"));
  EXPECT_EQ(config.wait_exit(20s), 2) << config.log();
  EXPECT_NE(config.log().find("/dev/zero: is a character device"), std::string::npos) << config.log();
}

TEST(HostileInputE2e, EverySignalThatStopsImudFlushesTheRecordingFirst) {
  for (const int sig : {SIGHUP, SIGUSR1, SIGQUIT, SIGINT}) {
    SCOPED_TRACE(::strsignal(sig));
    ScratchDir dir("signal" + std::to_string(sig));
    const std::string rec = dir.file("rec");
    ImudProcess imud({"--device", "sim:turntable", "--record", rec, "--listen", "127.0.0.1:0"}, dir.file("imud.log"));
    const auto port = imud.wait_for_port();
    ASSERT_NE(port, 0) << imud.log();
    std::int64_t last_seen_t_ns = 0;
    {
      Client c(port);
      c.send("?WATCH={\"enable\":true,\"json\":true};");
      for (int i = 0; i < 400; ++i) {
        const json att = c.next_of("ATT");
        ASSERT_TRUE(att.is_object());
        last_seen_t_ns = att["imud_t_ns"];
      }
      imud.signal(sig);
    }
    ASSERT_EQ(imud.wait_exit(), 0) << "died of the signal instead of shutting down\n" << imud.log();
    EXPECT_NE(imud.log().find(std::string("SIG") + ::sigabbrev_np(sig) + ": shutting down"), std::string::npos)
        << imud.log();
    std::vector<fs::path> dirs(fs::directory_iterator{rec}, fs::directory_iterator{});
    ASSERT_EQ(dirs.size(), 1u);
    // Everything a client received is in the recording: samples and estimates, complete lines.
    const std::string csv = (dirs[0] / "imu.csv").string(), tum = (dirs[0] / "estimate.tum").string();
    ASSERT_FALSE(read_text(csv).empty());
    ASSERT_FALSE(read_text(tum).empty());
    EXPECT_EQ(read_text(csv).back(), '\n');
    EXPECT_EQ(read_text(tum).back(), '\n');
    const auto samples = complete_data_lines(csv);
    ASSERT_FALSE(samples.empty());
    EXPECT_GE(std::stoll(samples.back().substr(0, samples.back().find(','))), last_seen_t_ns);
    const auto estimates = formats::read_tum_file(tum);
    ASSERT_FALSE(estimates.empty());
    EXPECT_GE(estimates.back().timestamp_ns, last_seen_t_ns)
        << "the recording ends " << (last_seen_t_ns - estimates.back().timestamp_ns) / 1'000'000
        << " ms before the last ATT a client received";
  }
}

TEST(HostileInputE2e, NumbersOutsideTheirRangeAreRefusedWithKeyValueAndRange) {
  ScratchDir dir("ranges");
  // imuctl sim --rate: 1e-300 Hz gave samples 1 ns apart without end; 1e9 Hz was accepted.
  // Refused by the option's check (CLI11's exit code for a bad value), before anything is written.
  EXPECT_EQ(run_imuctl(dir, {"sim", "turntable", "--duration", "0.01", "--rate", "1e-300", "--imu", dir.file("a.csv")},
                       "rate_low.log", 20s),
            kBadOptionExit);
  EXPECT_FALSE(fs::exists(dir.file("a.csv")));
  EXPECT_NE(read_text(dir.file("rate_low.log")).find("--rate: 1e-300 is outside its valid range [0.01, 1e+05]"),
            std::string::npos)
      << read_text(dir.file("rate_low.log"));
  EXPECT_EQ(run_imuctl(dir, {"sim", "turntable", "--duration", "0.001", "--rate", "1e9", "--imu", dir.file("b.csv")},
                       "rate_high.log", 20s),
            kBadOptionExit);
  EXPECT_NE(read_text(dir.file("rate_high.log")).find("--rate: 1e9 is outside its valid range"),
            std::string::npos)
      << read_text(dir.file("rate_high.log"));

  // replay:…?speed=1e-300 played at full speed.
  write_motion_csv(dir.file("motion.csv"), 100, 1000.0);
  {
    ImudProcess imud({"--device", "replay:" + dir.file("motion.csv") + "?speed=1e-300", "--listen", "127.0.0.1:0"},
                     dir.file("speed.log"));
    EXPECT_EQ(imud.wait_exit(20s), 1) << imud.log();
    EXPECT_NE(imud.log().find("speed = 1e-300 is outside its valid range [0.001, 1e+06]"), std::string::npos)
        << imud.log();
  }

  // The configuration file: a start-up phase of 1e300 s.
  write_text(dir.file("startup.toml"), "[[device]]\nuri = \"sim:turntable\"\nstartup_s = 1e300\n");
  {
    ImudProcess imud({"--config", dir.file("startup.toml"), "--listen", "127.0.0.1:0"}, dir.file("startup.log"));
    EXPECT_EQ(imud.wait_exit(20s), 2) << imud.log();
    EXPECT_NE(imud.log().find("startup.toml:3:13: device[0].startup_s = 1e+300 is outside its valid range [0, 3600]"),
              std::string::npos)
        << imud.log();
  }

  // A CSV timestamp of INT64_MIN gave ATT times in 1734: that line is now malformed (skipped by a
  // replay, counted), and the rest of the file plays with times of today.
  {
    std::string csv = read_text(dir.file("motion.csv"));
    const std::size_t first_data = csv.find('\n') + 1;
    csv.insert(first_data, std::to_string(std::numeric_limits<std::int64_t>::min()) + ",0,0,0,0,0,9.8,20,0,-40\n");
    write_text(dir.file("int64min.csv"), csv);
    ImudProcess imud({"--device", "replay:" + dir.file("int64min.csv") + "?loop=1", "--listen", "127.0.0.1:0"},
                     dir.file("int64min.log"));
    const auto port = imud.wait_for_port();
    ASSERT_NE(port, 0) << imud.log();
    Client c(port);
    c.send("?WATCH={\"enable\":true,\"json\":true};");
    const json att = c.next_of("ATT");
    ASSERT_TRUE(att.is_object());
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    ::gmtime_r(&now, &utc);
    EXPECT_EQ(att.value("time", "").substr(0, 4), std::to_string(1900 + utc.tm_year)) << att.dump();
  }
}

TEST(HostileInputE2e, PhysicallyAbsurdScenariosAreRefusedAtLoadWithTheKey) {
  ScratchDir dir("absurd");
  const std::string base = "[body]\nmass = 1.0\n";
  write_text(dir.file("inertia.toml"), base + "inertia = [1e-300, 1e-300, 1e-300]\n[run]\nduration = 1\n");
  write_text(dir.file("force.toml"), base + "inertia = [0.01, 0.01, 0.01]\n[[force]]\nvector = [1e300, 0, 0]\n"
                                            "[run]\nduration = 1\n");
  for (const auto& [file, key] : {std::pair{"inertia.toml", "body.inertia (smallest principal moment, kg m^2) = 1e-300"},
                                  std::pair{"force.toml", "force[0].|vector| (N) = 1e+300"}}) {
    SCOPED_TRACE(file);
    EXPECT_EQ(run_imuctl(dir, {"sim", dir.file(file), "--imu", dir.file("imu.csv")}, "sim.log", 20s), 1);
    EXPECT_NE(read_text(dir.file("sim.log")).find(key), std::string::npos) << read_text(dir.file("sim.log"));
    ImudProcess imud({"--device", "sim:" + dir.file(file), "--listen", "127.0.0.1:0"}, dir.file("imud.log"));
    EXPECT_EQ(imud.wait_exit(20s), 1) << imud.log();
    EXPECT_NE(imud.log().find(key), std::string::npos) << imud.log();
    EXPECT_NE(imud.log().find("is outside its valid range"), std::string::npos) << imud.log();
  }
}

TEST(HostileInputE2e, EmptyRecordDirectoryIsRefused) {
  ScratchDir dir("emptyrecord");
  write_text(dir.file("imud.toml"), "[record]\ndir = \"\"\n");
  ImudProcess imud({"--config", dir.file("imud.toml"), "--listen", "127.0.0.1:0"}, dir.file("imud.log"));
  EXPECT_EQ(imud.wait_exit(20s), 2) << imud.log();
  EXPECT_NE(imud.log().find("record.dir: is empty"), std::string::npos) << imud.log();
}

TEST(HostileInputE2e, ImuctlSkipsALastLineCutByAFullDiskButNotABadLineInTheMiddle) {
  ScratchDir dir("cutline");
  write_motion_csv(dir.file("whole.csv"), 300, 200.0);
  const std::string whole = read_text(dir.file("whole.csv"));
  // Cut inside the last line's second number, as a full disk leaves it.
  const std::size_t last_line = whole.rfind('\n', whole.size() - 2) + 1;
  write_text(dir.file("cut.csv"), whole.substr(0, last_line + 22));
  ASSERT_EQ(run_imuctl(dir, {"fuse", dir.file("cut.csv"), "--out", dir.file("cut.tum")}, "fuse.log"), 0)
      << read_text(dir.file("fuse.log"));
  EXPECT_NE(read_text(dir.file("fuse.log")).find("cut.csv:301: last line cut short (no final newline), skipped"),
            std::string::npos)
      << read_text(dir.file("fuse.log"));
  const auto estimates = formats::read_tum_file(dir.file("cut.tum"));
  EXPECT_EQ(estimates.size(), 299u);  // 300 samples, the cut one skipped

  // The estimate cut in its last line, against itself whole: every complete row scores, error 0.
  const std::string tum = read_text(dir.file("cut.tum"));
  write_text(dir.file("cut_estimate.tum"), tum.substr(0, tum.size() - 9));
  ASSERT_EQ(run_imuctl(dir, {"eval", dir.file("cut_estimate.tum"), dir.file("cut.tum")}, "eval.log"), 0)
      << read_text(dir.file("eval.log"));
  const std::string eval = read_text(dir.file("eval.log"));
  EXPECT_NE(eval.find("cut_estimate.tum:"), std::string::npos) << eval;
  EXPECT_NE(eval.find("last line cut short (no final newline), skipped"), std::string::npos) << eval;
  EXPECT_NE(eval.find("matched 298 rows"), std::string::npos) << eval;
  EXPECT_NE(eval.find("total_rmse_deg 0.0000"), std::string::npos) << eval;

  // A bad line in the middle is still an error, with its number.
  std::string middle = whole;
  const std::size_t line_10 = [&] {
    std::size_t at = 0;
    for (int i = 0; i < 10; ++i) at = middle.find('\n', at) + 1;
    return at;
  }();
  middle.insert(line_10, "123,4,5\n");
  write_text(dir.file("middle.csv"), middle);
  EXPECT_EQ(run_imuctl(dir, {"fuse", dir.file("middle.csv"), "--out", dir.file("middle.tum")}, "middle.log"), 1);
  EXPECT_NE(read_text(dir.file("middle.log")).find("middle.csv:11: expected 7 or 10 comma-separated columns, found 3"),
            std::string::npos)
      << read_text(dir.file("middle.log"));
}

}  // namespace
}  // namespace imud::e2e
