// imuctl hid list | describe PATH|DESCRIPTOR_FILE: the HID devices present and which decoder would
// read them, and a parsed report descriptor for someone whose sensor does not work yet.

#include "commands.hpp"

#include "imud/formats/regular_file.hpp"

#include "imud/drivers/hid/descriptor_text.hpp"
#include "imud/drivers/hid/hid_recording.hpp"
#include "imud/drivers/hid/hidapi_device.hpp"
#include "imud/drivers/hid/report_decoder.hpp"
#include "imud/drivers/hid/report_descriptor.hpp"
#include "imud/drivers/hid/sensor_group.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

namespace imud::imuctl {

namespace {

namespace hid = drivers::hid;

int run_list() {
  std::vector<hid::HidDeviceInfo> devices;
  try {
    devices = hid::enumerate_hid_devices();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  if (devices.empty()) {
    std::printf("no HID devices (is /dev/hidraw* present? hidapi's hidraw backend lists only those)\n");
    return 0;
  }
  for (const auto& d : devices) {
    // A hub's lone sensors are read together with their siblings (sensor_group.hpp).
    const auto group = hid::find_sensor_group(d, devices);
    const auto match = hid::match_hid_driver(group.members.size() > 1 ? group.merged : d);
    std::string name = d.manufacturer.empty() ? d.product : d.manufacturer + " " + d.product;
    std::printf("%04x:%04x  %-14s %-9s %s\n", d.vendor_id, d.product_id, d.path.c_str(),
                std::string(hid::to_string(d.bus)).c_str(), name.c_str());
    if (!group.note.empty()) std::printf("    %s\n", group.note.c_str());
    if (match.driver)
      std::printf("    decoder %s: %s  (device: %s)\n", std::string(match.driver->name).c_str(), match.reason.c_str(),
                  hid::stable_uri(group.members.front()).c_str());
    else
      std::printf("    no decoder: %s\n", match.reason.c_str());
  }
  return 0;
}

bool looks_like_hex_text(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isxdigit(static_cast<unsigned char>(c)) || std::isspace(static_cast<unsigned char>(c));
  });
}

// A hidraw node (its descriptor from sysfs), an imud HID recording, a descriptor as hex text, or the
// raw bytes (a copy of sysfs report_descriptor).
std::vector<std::uint8_t> load_descriptor(const std::string& what) {
  if (what.starts_with("/dev/")) {
    std::string problem;
    auto bytes = hid::read_sysfs_report_descriptor(what, problem);
    if (bytes.empty()) throw std::runtime_error(what + ": " + problem);
    return bytes;
  }
  const std::string content = formats::read_regular_file(what);  // not a device or a FIFO, read without end
  if (content.starts_with("# imud hid recording")) {
    auto rec = hid::parse_hid_recording(content, what);
    if (rec.device.report_descriptor.empty()) throw std::runtime_error(what + ": the recording has no descriptor line");
    return rec.device.report_descriptor;
  }
  if (looks_like_hex_text(content)) return hid::parse_hex_bytes(content);
  return {content.begin(), content.end()};
}

int run_describe(const std::string& what) {
  std::vector<std::uint8_t> bytes;
  try {
    bytes = load_descriptor(what);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  std::printf("%s: %zu descriptor bytes\n", what.c_str(), bytes.size());
  try {
    const auto d = hid::parse_report_descriptor(bytes);
    std::fputs(hid::describe_descriptor(d).c_str(), stdout);
  } catch (const hid::DescriptorError& e) {
    spdlog::error("{}: {}", what, e.what());
    return 1;
  }
  return 0;
}

}  // namespace

void add_hid_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("hid", "HID devices: list them, or show a report descriptor");
  cmd->require_subcommand(1);
  auto* list =
      cmd->add_subcommand("list", "List the HID devices present, with the decoder that would read each (or why none)");
  list->callback([] { exit_code() = run_list(); });
  auto what = std::make_shared<std::string>();
  auto* describe = cmd->add_subcommand("describe", "Parse a report descriptor: a /dev/hidrawN, a recording, or a file");
  describe->add_option("source", *what, "/dev/hidrawN, an imud HID recording, or a descriptor file (binary or hex text)")
      ->required();
  describe->callback([what] { exit_code() = run_describe(*what); });
}

}  // namespace imud::imuctl
