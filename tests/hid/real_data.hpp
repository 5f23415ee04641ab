#pragma once
// The committed copies of real devices' descriptors and feature reports (tests/data/real/hid, its
// README has their sources), for tests that put synthesised input reports behind them.

#include "imud/drivers/hid/hid_recording.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace imud::drivers::hid::real {

inline std::string data_path(const std::string& name) {
  std::string path = IMUD_SOURCE_DIR;
  path += "/tests/data/real/hid/";
  path += name;
  return path;
}

inline std::string file_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A report descriptor as its .descriptor.hex file holds it.
inline std::vector<std::uint8_t> descriptor(const std::string& name) {
  return parse_hex_bytes(file_text(data_path(name + ".descriptor.hex")));
}

/// A feature report of sony_feature_reports.json, e.g. "PS4ControllerUSB:2".
inline std::vector<std::uint8_t> feature(const std::string& key) {
  const auto json = nlohmann::json::parse(file_text(data_path("sony_feature_reports.json")));
  return json.at(key).get<std::vector<std::uint8_t>>();
}

inline std::string hex(const std::vector<std::uint8_t>& bytes) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s;
  for (const auto b : bytes) {
    if (!s.empty()) s += ' ';
    s += kDigits[b >> 4];
    s += kDigits[b & 0xF];
  }
  return s;
}

}  // namespace imud::drivers::hid::real
