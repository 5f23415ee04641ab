// The regression path of gpsd's test/daemon: every real capture in tests/data/real is replayed by
// the real imud binary (`replay:` at speed=max) and what a client receives is compared, line by
// line, with a committed golden file, tests/data/real/golden/NAME.jsonl. The captures are listed
// in tests/data/real/golden/captures.txt (one line each: adding a capture is adding a line).
//
// The stream is made deterministic by what it compares: every key of the client's ATT, IMU and
// DEVICE objects for the device, except those that carry the host's wall clock or steady clock:
// `time` (wall-clock placement of a device clock that is not Unix time), `imud_t_in_ns`, and
// DEVICE's `activated` (compared only as set or 0). Device time (`imud_t_ns`) is compared exactly,
// other numbers within 1e-6 (relative, or absolute below 1), so a compiler that rounds the last
// bit of the filter differently passes and a changed decoder or filter does not.
//
// IMUD_GOLDEN_REGENERATE=1 writes the golden files instead of comparing (scripts/regenerate-golden.sh).
//
// The client must see the stream from its first sample: each capture is named by a path that does
// not exist yet when imud starts, so imud retries the device (PROTOCOL.md, "Devices that are not
// there"); once every client watches, the files are put in place and the next retry opens them.

#include "imud_process.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace imud::e2e {
namespace {

namespace fs = std::filesystem;

struct Capture {
  std::string name;
  std::string file;  // under tests/data/real
  json watch;
};

fs::path real_dir() { return fs::path(IMUD_SOURCE_DIR) / "tests" / "data" / "real"; }

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::vector<Capture> captures() {
  std::vector<Capture> out;
  std::ifstream in(real_dir() / "golden" / "captures.txt");
  for (std::string line; std::getline(in, line);) {
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    std::stringstream parts(line);
    std::string name, file, watch;
    std::getline(parts, name, '|');
    std::getline(parts, file, '|');
    std::getline(parts, watch);
    out.push_back({trim(name), trim(file), json::parse(trim(watch))});
  }
  return out;
}

/// An object as it is compared (see the header).
json normalized(json j) {
  j.erase("time");
  j.erase("imud_t_in_ns");
  if (j.contains("activated")) j["activated"] = j["activated"].is_string() ? json("set") : json(0);
  return j;
}

bool same(const json& golden, const json& actual, const std::string& key, std::string& why) {
  if (golden.is_number_float() || actual.is_number_float()) {
    if (!golden.is_number() || !actual.is_number()) {
      why = key;
      return false;
    }
    const double g = golden.get<double>(), a = actual.get<double>();
    if (std::abs(g - a) <= 1e-6 * std::max(1.0, std::abs(g))) return true;
    why = key + ": " + golden.dump() + " → " + actual.dump();
    return false;
  }
  if (golden.is_object() && actual.is_object()) {
    for (const auto& [k, v] : golden.items())
      if (!actual.contains(k)) {
        why = key + "." + k + " is gone";
        return false;
      }
    for (const auto& [k, v] : actual.items()) {
      if (!golden.contains(k)) {
        why = key + "." + k + " is new";
        return false;
      }
      if (!same(golden[k], v, key + "." + k, why)) return false;
    }
    return true;
  }
  if (golden.is_array() && actual.is_array() && golden.size() == actual.size()) {
    for (std::size_t i = 0; i < golden.size(); ++i)
      if (!same(golden[i], actual[i], key + "[" + std::to_string(i) + "]", why)) return false;
    return true;
  }
  if (golden == actual) return true;
  why = key + ": " + golden.dump() + " → " + actual.dump();
  return false;
}

/// A readable account of how `actual` differs from the golden lines; empty when they agree.
std::string compare(const std::vector<std::string>& golden, const std::vector<std::string>& actual) {
  std::ostringstream out;
  int shown = 0;
  std::size_t differing = 0;
  for (std::size_t i = 0; i < std::max(golden.size(), actual.size()); ++i) {
    std::string why;
    if (i >= golden.size())
      why = "new line";
    else if (i >= actual.size())
      why = "line missing";
    else
      same(json::parse(golden[i]), json::parse(actual[i]), "", why);
    if (why.empty()) continue;
    ++differing;
    if (shown++ < 12) {
      out << "  line " << i + 1 << " (" << why << ")\n";
      if (i < golden.size()) out << "    - " << golden[i] << "\n";
      if (i < actual.size()) out << "    + " << actual[i] << "\n";
    }
  }
  if (differing == 0) return {};
  return std::to_string(differing) + " of " + std::to_string(golden.size()) + " golden lines differ (" +
         std::to_string(actual.size()) + " now):\n" + out.str();
}

std::vector<std::string> read_lines(const fs::path& p) {
  std::vector<std::string> lines;
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

TEST(GoldenE2e, RealCapturesReplayToTheirGoldenStreams) {
  const auto list = captures();
  ASSERT_FALSE(list.empty());
  const bool regenerate = std::getenv("IMUD_GOLDEN_REGENERATE") != nullptr;
  ScratchDir dir("golden");
  std::string config;
  for (const auto& c : list) {
    const fs::path name = fs::path(c.file).filename();
    config += "[[device]]\nuri = \"replay:" + dir.file(name.string()) + "?speed=max\"\nname = \"" + c.name +
              "\"\n\n";
  }
  write_text(dir.file("imud.toml"), config);
  ImudProcess imud({"--config", dir.file("imud.toml"), "--listen", "127.0.0.1:0"}, dir.file("imud.log"));
  const auto port = imud.wait_for_port();
  ASSERT_NE(port, 0) << imud.log();

  std::vector<std::unique_ptr<Client>> clients;
  for (const auto& c : list) {
    json watch = c.watch;
    watch["enable"] = true;
    watch["json"] = true;
    watch["device"] = c.name;
    clients.push_back(std::make_unique<Client>(port));
    clients.back()->send("?WATCH=" + watch.dump() + ";");
    clients.back()->next_of("WATCH");
  }
  for (const auto& c : list) {
    const fs::path to = dir.file(fs::path(c.file).filename().string());
    fs::copy_file(real_dir() / c.file, to.string() + ".part");
    fs::rename(to.string() + ".part", to);
  }

  for (std::size_t i = 0; i < list.size(); ++i) {
    SCOPED_TRACE(list[i].name);
    std::vector<std::string> lines;
    bool was_active = false;
    while (true) {
      const json j = clients[i]->next(120s);
      if (!j.is_object()) break;
      const std::string cls = j.value("class", "");
      if (cls != "ATT" && cls != "IMU" && cls != "DEVICE") continue;
      lines.push_back(normalized(j).dump());
      if (cls == "DEVICE" && j["activated"].is_string()) was_active = true;
      if (cls == "DEVICE" && !j["activated"].is_string() && was_active) break;  // the end of the capture
    }
    const fs::path golden = real_dir() / "golden" / (list[i].name + ".jsonl");
    if (regenerate) {
      std::ofstream out(golden);
      for (const auto& l : lines) out << l << "\n";
      continue;
    }
    ASSERT_TRUE(fs::exists(golden)) << golden << " is missing: run scripts/regenerate-golden.sh";
    const std::string differences = compare(read_lines(golden), lines);
    EXPECT_TRUE(differences.empty()) << list[i].name << ": the stream differs from " << golden << "\n"
                                     << differences
                                     << "If the change is meant, run scripts/regenerate-golden.sh "
                                     << "and commit the golden files with it.";
  }
  imud.signal(SIGTERM);
  EXPECT_EQ(imud.wait_exit(), 0);
}

}  // namespace
}  // namespace imud::e2e
