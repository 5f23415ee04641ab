// Bad files against the real imud: recordings to replay that are empty, cut short or corrupted,
// and a recording directory that fills up or is read-only. Each gets a clear message; the other
// devices and the clients lose nothing.

#include "imud_process.hpp"
#include "watcher.hpp"

#include "imud/formats/euroc_csv.hpp"

#include <gtest/gtest.h>

#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <limits>
#include <random>

namespace imud::e2e {
namespace {

/// A small tmpfs of its own at `dir`, so a test can fill a file system or make one read-only.
/// Needs root (CI runs as root); otherwise the test says so and is skipped.
class SmallFileSystem {
 public:
  SmallFileSystem(const std::string& dir, const std::string& options) : dir_(dir) {
    std::filesystem::create_directories(dir);
    mounted_ = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, options.c_str()) == 0;
    if (!mounted_) error_ = std::strerror(errno);
  }
  ~SmallFileSystem() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  const std::string& error() const { return error_; }

 private:
  std::string dir_;
  bool mounted_ = false;
  std::string error_;
};

TEST(FileFaultsE2e, EmptyTruncatedAndCorruptedRecordingsReplayWhatIsThereOthersUntouched) {
  ScratchDir files("badfiles-in");
  write_motion_csv(files.file("whole.csv"), 400, 1000.0);
  const std::string whole = read_text(files.file("whole.csv"));
  write_text(files.file("empty.csv"), "");
  // Cut in the middle of line 202 (the header is line 1, then 200 whole samples), as a crash leaves a file.
  std::size_t cut = 0;
  for (int line = 0; line < 201; ++line) cut = whole.find('\n', cut) + 1;
  write_text(files.file("cut.csv"), whole.substr(0, cut + 17));
  // 25 bytes overwritten with random ones somewhere after the header.
  std::string corrupt = whole;
  std::mt19937 rng(3);
  for (int i = 0; i < 25; ++i) corrupt[200 + rng() % (corrupt.size() - 200)] = static_cast<char>(rng() % 256);
  write_text(files.file("corrupt.csv"), corrupt);
  // What the corrupted file must give, worked out with the reader the tests trust (formats/) and
  // the tracker's rules: a line whose damage still parses may carry a time before the last one.
  formats::EurocCsvReader reference(files.file("corrupt.csv"), formats::CsvReadOptions{true});
  fusion::ImuSample s;
  std::size_t samples = 0, estimates = 0;
  std::int64_t last_ns = std::numeric_limits<std::int64_t>::min();
  while (reference.next(s)) {
    ++samples;
    if (s.gyro_rad_s.allFinite() && s.gyro_rad_s.cwiseAbs().maxCoeff() < 1e3 && s.timestamp_ns > last_ns) {
      ++estimates;
      last_ns = s.timestamp_ns;
    }
  }
  ASSERT_GT(reference.skipped_lines(), 0u);

  Running r("badfiles", {"--config", "@DIR@/imud.toml"},
            "[[device]]\nuri = \"replay:" + files.file("empty.csv") + "\"\nname = \"empty\"\n" +
                "[[device]]\nuri = \"replay:" + files.file("cut.csv") + "\"\nname = \"cut\"\n" +
                "[[device]]\nuri = \"replay:" + files.file("corrupt.csv") + "\"\nname = \"corrupt\"\n" +
                "[[device]]\nuri = \"replay:@DIR@/motion.csv?loop=1\"\nname = \"steady\"\n");
  ASSERT_NE(r.port, 0) << r.imud->log();
  Watcher w(r.port);
  ASSERT_TRUE(r.imud->wait_for_log("corrupt: end of data", 30s)) << r.imud->log();
  ASSERT_TRUE(w.wait([&] { return w.att_t_ns["steady"].size() > 1500; }, 30s));
  w.stop();

  const std::string corrupt_summary = "corrupt: " + std::to_string(samples) + " samples in, " +
                                      std::to_string(estimates) + " estimates";
  EXPECT_EQ(gaps_in(w.att_t_ns["steady"]), 0) << "the steady device lost reports";
  EXPECT_EQ(w.bad_lines, 0);
  const std::string log = r.imud->log();
  EXPECT_NE(log.find(corrupt_summary), std::string::npos) << corrupt_summary << "\n" << log;
  EXPECT_NE(log.find("empty: 0 samples in"), std::string::npos) << log;
  EXPECT_NE(log.find("cut: 200 samples in"), std::string::npos) << log;
  EXPECT_NE(log.find("cut.csv: skipped 1 malformed lines (first: line 202"), std::string::npos) << log;
  EXPECT_NE(log.find("corrupt.csv: skipped " + std::to_string(reference.skipped_lines()) + " malformed lines"),
            std::string::npos)
      << log;
}

TEST(FileFaultsE2e, RecordingDirectoryFillingUpStopsTheRecordingNotTheStream) {
  ScratchDir scratch("diskfull-fs");
  SmallFileSystem disk(scratch.file("rec"), "size=96k");
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (" << disk.error() << "); needs root";

  Running r("diskfull", {"--device", "replay:@DIR@/motion.csv?loop=1", "--record", scratch.file("rec")});
  ASSERT_NE(r.port, 0) << r.imud->log();
  Watcher w(r.port);
  // About 100 bytes a sample into imu.csv and 60 into estimate.tum: 96 KiB last well under a second.
  ASSERT_TRUE(r.imud->wait_for_log("recording of this device stopped", 30s)) << r.imud->log();
  std::size_t at_failure;
  {
    std::lock_guard lock(w.mutex);
    at_failure = w.att_t_ns.begin() == w.att_t_ns.end() ? 0 : w.att_t_ns.begin()->second.size();
  }
  ASSERT_TRUE(w.wait([&] { return !w.att_t_ns.empty() && w.att_t_ns.begin()->second.size() > at_failure + 1500; }, 30s))
      << "the stream stopped with the recording\n" << r.imud->log();
  w.stop();
  EXPECT_EQ(gaps_in(w.att_t_ns.begin()->second), 0) << "reports were lost when the disk filled up";

  const std::string log = r.imud->log();
  EXPECT_NE(log.find("No space left on device"), std::string::npos) << log;
  EXPECT_EQ(log.find("recording of this device stopped"), log.rfind("recording of this device stopped"))
      << "said once, not for every write";
  r.imud->signal(SIGTERM);
  EXPECT_EQ(r.imud->wait_exit(), 0) << r.imud->log();
  r.imud.reset();

  // What was written before the disk filled up reads back: whole lines in order, the cut one skipped.
  const auto device_dirs = std::vector<std::filesystem::path>(std::filesystem::directory_iterator(scratch.file("rec")),
                                                              std::filesystem::directory_iterator());
  ASSERT_EQ(device_dirs.size(), 1u);
  formats::EurocCsvReader recorded((device_dirs[0] / "imu.csv").string(), formats::CsvReadOptions{true});
  std::vector<std::int64_t> t_ns;
  fusion::ImuSample s;
  while (recorded.next(s)) t_ns.push_back(s.timestamp_ns);
  EXPECT_GT(t_ns.size(), 100u);
  EXPECT_LE(recorded.skipped_lines(), 1u);
  EXPECT_EQ(gaps_in(t_ns), 0);
}

TEST(FileFaultsE2e, ReadOnlyRecordingDirectoryIsRefusedAtStartWithTheReason) {
  ScratchDir scratch("readonly-fs");
  SmallFileSystem disk(scratch.file("rec"), "size=1m");
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (" << disk.error() << "); needs root";
  ASSERT_EQ(::mount(nullptr, scratch.file("rec").c_str(), nullptr, MS_REMOUNT | MS_RDONLY, nullptr), 0)
      << std::strerror(errno);
  ImudProcess imud({"--device", "sim:turntable", "--record", scratch.file("rec"), "--listen", "127.0.0.1:0"},
                   scratch.file("imud.log"));
  EXPECT_EQ(imud.wait_exit(), 1) << imud.log();
  EXPECT_NE(imud.log().find("Read-only file system"), std::string::npos) << imud.log();
}

TEST(FileFaultsE2e, BrokenScenarioFilesFailAtStartNamingFileAndKey) {
  ScratchDir dir("scenarios");
  const std::string whole = read_text((std::filesystem::path(IMUD_SOURCE_DIR) / "sim/scenarios/spin_in_place.toml").string());
  const std::size_t mass_line = whole.find("mass = 0.1");
  ASSERT_NE(mass_line, std::string::npos);
  auto check = [&](const std::string& name, const std::string& text, const std::string& expected) {
    write_text(dir.file(name), text);
    ImudProcess imud({"--device", "sim:" + dir.file(name), "--listen", "127.0.0.1:0"}, dir.file(name + ".log"));
    EXPECT_EQ(imud.wait_exit(), 1) << name << "\n" << imud.log();
    EXPECT_NE(imud.log().find(expected), std::string::npos) << name << ": expected '" << expected << "'\n"
                                                            << imud.log();
  };
  check("empty.toml", "", "body: missing (required)");
  // Cut inside the value of mass (0.1 -> 0): the file parses, the value is refused.
  check("cut.toml", whole.substr(0, mass_line + 8), "body.mass: must be > 0, got 0 (line 4)");
  // Cut inside an array: a TOML syntax error, with its line.
  check("cut_array.toml", whole.substr(0, whole.find("[0.0, 2e-4")), "cut_array.toml:5:");
  check("binary.toml", std::string("\x00\xff\x13[body\x01", 8), "binary.toml:1:");
}

}  // namespace
}  // namespace imud::e2e
