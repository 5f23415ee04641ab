#pragma once
// Recorded HID report streams and a device that plays them back, so the device loop (HidSource)
// runs in tests exactly as it runs on hardware.
//
// The format is text, one item per line; '#' starts a comment line; bytes are hex pairs:
//   # imud hid recording v1                      (first line, required)
//   device vid=054c pid=09cc bus=usb product=Wireless Controller
//   descriptor 05 01 09 05 a1 01 …               (repeatable: the bytes are appended)
//   feature 02 …                                 (what reading that feature report returns, id first)
//   input 4000 01 7f 80 …                        (an input report arriving 4000 µs after the last one)
//   gone                                         (the device unplugs here)
// After a `gone`, the next open attempt finds no device; the one after that opens it again and the
// reports that follow play. Everything else the device was asked to do is kept for inspection.

#include "imud/drivers/hid/hid_device.hpp"
#include "imud/drivers/hid/hid_target.hpp"

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace imud::drivers::hid {

struct RecordedReport {
  std::int64_t delay_us = 0;
  std::vector<std::uint8_t> bytes;
};

struct HidRecording {
  HidDeviceInfo device;
  std::map<std::uint8_t, std::vector<std::uint8_t>> feature_reports;
  std::vector<std::vector<RecordedReport>> segments;  // split at each `gone`
};

/// Throws std::runtime_error naming the file and line of the first problem.
HidRecording read_hid_recording(const std::string& path);
HidRecording parse_hid_recording(const std::string& text, const std::string& name);

/// Hex pairs separated by spaces ("05 01 09"); throws std::invalid_argument on anything else.
std::vector<std::uint8_t> parse_hex_bytes(const std::string& text);

class HidPlayback {
 public:
  /// paced: reports arrive after their recorded delays; otherwise as fast as they are read.
  explicit HidPlayback(HidRecording recording, bool paced = false);

  /// An opener for HidSource (it ignores the target: the recording is the device).
  std::function<std::unique_ptr<HidDevice>(const HidTarget&)> opener();

  /// Every segment has been opened and read to its end.
  bool finished() const;
  /// Feature reports the decoder sent, in order.
  std::vector<std::vector<std::uint8_t>> sent_feature_reports() const;
  /// Open attempts, successful or not.
  int open_attempts() const;

  struct State;

 private:
  std::shared_ptr<State> state_;
};

}  // namespace imud::drivers::hid
