#pragma once
// Test helpers: a scratch directory, generated EuRoC CSV files, and the real imud binary as a child
// process whose log goes to a file the test can search.

#include "tcp_client.hpp"
#include "temp_dir.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace imud::e2e {

using json = nlohmann::json;
using namespace std::chrono_literals;

/// The one device directory under a recording (`--record DIR` makes one per device); a test
/// failure, and DIR itself, when there is not exactly one.
std::filesystem::path only_device_dir(const std::filesystem::path& record_dir);

/// The suites' one temporary directory (tests/support/temp_dir.hpp), by its end-to-end name.
using ScratchDir = imud::testing::TempDir;

/// Writes `count` samples at `rate_hz` of a slow wobble (gyro, accel near 1 g, and a magnetometer).
void write_motion_csv(const std::string& path, int count, double rate_hz);
void write_text(const std::string& path, const std::string& text);
std::string read_text(const std::string& path);
/// Non-comment, non-empty lines.
std::vector<std::string> data_lines(const std::string& path);
/// How often `what` occurs in `text` (a log), overlapping occurrences included.
long count_of(const std::string& text, const std::string& what);
/// The resident set of process `pid` [KiB] (VmRSS in /proc/PID/status), -1 when unknown.
long resident_kib(int pid);

/// Built with AddressSanitizer (GCC's macro or clang's feature), whose quarantine keeps freed memory
/// resident: the tests that bound the daemon's memory growth do not check it then.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif
#else
inline constexpr bool kAddressSanitizer = false;
#endif

class ImudProcess {
 public:
  /// Starts imud with `args`, stdout and stderr into `log_path`.
  ImudProcess(std::vector<std::string> args, std::string log_path);
  /// Starts another program (imuctl) the same way.
  ImudProcess(const std::string& program, std::vector<std::string> args, std::string log_path);
  ~ImudProcess();  // SIGKILL if still running

  /// Waits for "listening on HOST:PORT" in the log; returns the port (0 when it did not appear).
  std::uint16_t wait_for_port(std::chrono::milliseconds timeout = 60s);
  /// Waits until the log contains `text`.
  bool wait_for_log(const std::string& text, std::chrono::milliseconds timeout = 60s);
  std::string log() const;
  void signal(int sig);
  /// Waits for the process to exit; returns its exit code, or nullopt on timeout or a signal death.
  std::optional<int> wait_exit(std::chrono::milliseconds timeout = 60s);
  int pid() const { return pid_; }

 private:
  int pid_ = -1;
  std::string log_path_;
};

/// imud replaying a looping 1 kHz file (at `speed`), listening on a free loopback port; stopped
/// with SIGTERM at the end.
struct Running {
  ScratchDir dir;
  std::unique_ptr<ImudProcess> imud;
  std::uint16_t port = 0;

  /// "@DIR@" in `args` and `config` becomes the scratch directory; a non-empty `config` is
  /// written to @DIR@/imud.toml first.
  Running(const std::string& tag, std::vector<std::string> args, std::string config = {});
  ~Running();
};

/// The imud under test: this build's, or $IMUD_E2E_IMUD when set.
std::string imud_binary();
std::string imuctl_binary();

/// A connected client that has read the VERSION banner.
struct Client {
  daemon::TcpLineClient tcp;
  explicit Client(std::uint16_t port);
  void send(const std::string& request) { tcp.send(request); }
  /// Next JSON object; fails the test (returns null) on timeout.
  json next(std::chrono::milliseconds timeout = 30s);
  /// Next object of class `cls`, skipping others.
  json next_of(const std::string& cls, std::chrono::milliseconds timeout = 30s);
};

}  // namespace imud::e2e
