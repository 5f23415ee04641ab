#include "imud_process.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

namespace imud::e2e {

std::filesystem::path only_device_dir(const std::filesystem::path& record_dir) {
  std::vector<std::filesystem::path> dirs;
  for (const auto& e : std::filesystem::directory_iterator(record_dir))
    if (e.is_directory()) dirs.push_back(e.path());
  EXPECT_EQ(dirs.size(), 1u) << record_dir;
  return dirs.empty() ? record_dir : dirs[0];
}

namespace fs = std::filesystem;

void write_motion_csv(const std::string& path, int count, double rate_hz) {
  std::ofstream out(path);
  out << "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
         "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2],m_RS_S_x [uT],m_RS_S_y [uT],m_RS_S_z [uT]\n";
  out.precision(17);
  for (int i = 0; i < count; ++i) {
    const double t = i / rate_hz;
    const auto t_ns = static_cast<long long>(std::llround(t * 1e9)) + 1'000'000;
    out << t_ns << ',' << 0.2 * std::sin(t) << ',' << 0.1 * std::cos(0.7 * t) << ',' << 0.5 * std::sin(0.3 * t) << ','
        << 0.3 * std::sin(2 * t) << ',' << 0.2 << ',' << 9.8 << ',' << 20 << ',' << 5 * std::sin(t) << ',' << -40
        << '\n';
  }
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

long count_of(const std::string& text, const std::string& what) {
  long n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

long resident_kib(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  while (in >> key) {
    if (key == "VmRSS:") {
      long kib = 0;
      in >> kib;
      return kib;
    }
    in.ignore(1 << 16, '\n');
  }
  return -1;
}

std::vector<std::string> data_lines(const std::string& path) {
  std::vector<std::string> out;
  std::istringstream in(read_text(path));
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') out.push_back(line);
  return out;
}

Running::Running(const std::string& tag, std::vector<std::string> args, std::string config) : dir(tag) {
  write_motion_csv(dir.file("motion.csv"), 2000, 1000.0);
  auto expand = [this](std::string& a) {
    for (auto at = a.find("@DIR@"); at != std::string::npos; at = a.find("@DIR@")) a.replace(at, 5, dir.path().string());
  };
  for (auto& a : args) expand(a);
  if (!config.empty()) {
    expand(config);
    write_text(dir.file("imud.toml"), config);
  }
  args.insert(args.end(), {"--listen", "127.0.0.1:0"});
  imud = std::make_unique<ImudProcess>(args, dir.file("imud.log"));
  port = imud->wait_for_port();
}

Running::~Running() {
  if (imud) {
    imud->signal(SIGTERM);
    imud->wait_exit();
  }
}

std::string imud_binary() {
  // IMUD_E2E_IMUD runs the suite against another build of imud (an older one, to see a test fail
  // before its fix).
  if (const char* other = std::getenv("IMUD_E2E_IMUD"); other && *other) return other;
  return (fs::path(IMUD_BINARY_DIR) / "daemon" / "imud").string();
}
std::string imuctl_binary() { return (fs::path(IMUD_BINARY_DIR) / "daemon" / "imuctl").string(); }

ImudProcess::ImudProcess(std::vector<std::string> args, std::string log_path)
    : ImudProcess(imud_binary(), std::move(args), std::move(log_path)) {}

ImudProcess::ImudProcess(const std::string& program, std::vector<std::string> args, std::string log_path)
    : log_path_(std::move(log_path)) {
  args.insert(args.begin(), program);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_ = ::fork();
  if (pid_ == 0) {
    const int fd = ::open(log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
}

ImudProcess::~ImudProcess() {
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
}

std::string ImudProcess::log() const { return read_text(log_path_); }

bool ImudProcess::wait_for_log(const std::string& text, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (log().find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

std::uint16_t ImudProcess::wait_for_port(std::chrono::milliseconds timeout) {
  // The whole line, newline included: the log may be read while the line is half written.
  // (Plain string search: std::regex trips a false -Wmaybe-uninitialized in g++ 12 with ASan.)
  const std::string marker = "listening on ";
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    const std::string text = log();
    const auto at = text.find(marker);
    const auto eol = at == std::string::npos ? std::string::npos : text.find('\n', at);
    if (eol != std::string::npos) {
      const auto colon = text.rfind(':', eol);
      if (colon != std::string::npos && colon > at) return static_cast<std::uint16_t>(std::stoi(text.substr(colon + 1)));
    }
    std::this_thread::sleep_for(20ms);
  }
  return 0;
}

void ImudProcess::signal(int sig) {
  if (pid_ > 0) ::kill(pid_, sig);
}

std::optional<int> ImudProcess::wait_exit(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (pid_ > 0 && std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      pid_ = -1;
      if (WIFEXITED(status)) return WEXITSTATUS(status);
      return std::nullopt;
    }
    std::this_thread::sleep_for(20ms);
  }
  return std::nullopt;
}

Client::Client(std::uint16_t port) {
  tcp.connect("127.0.0.1", port, 10s);
  const json banner = next();
  EXPECT_EQ(banner.value("class", ""), "VERSION") << banner.dump();
}

json Client::next(std::chrono::milliseconds timeout) {
  const auto line = tcp.read_line(timeout);
  if (!line) {
    ADD_FAILURE() << "no line from imud within " << timeout.count() << " ms";
    return json();
  }
  EXPECT_EQ(line->find("null"), std::string::npos) << *line;
  json j = json::parse(*line, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << *line;
  return j;
}

json Client::next_of(const std::string& cls, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    const auto line = tcp.read_line(left);
    if (!line) break;
    json j = json::parse(*line, nullptr, false);
    if (j.is_object() && j.value("class", "") == cls) return j;
  }
  ADD_FAILURE() << "no " << cls << " object from imud within " << timeout.count() << " ms";
  return json();
}

}  // namespace imud::e2e
