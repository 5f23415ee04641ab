#include "imud/drivers/hid/hid_recording.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace imud::drivers::hid {

struct HidPlayback::State {
  HidRecording recording;
  bool paced = false;
  mutable std::mutex mutex;
  std::size_t next_segment = 0;
  bool absent_once = false;  // the attempt after a `gone` finds nothing
  bool last_segment_done = false;
  int open_attempts = 0;
  std::vector<std::vector<std::uint8_t>> sent;
};

namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

class PlaybackDevice final : public HidDevice {
 public:
  PlaybackDevice(std::shared_ptr<HidPlayback::State> state, std::size_t segment)
      : state_(std::move(state)), segment_(segment), next_due_(std::chrono::steady_clock::now()) {}

  const HidDeviceInfo& info() const override { return state_->recording.device; }

  std::size_t read_input_report(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) override {
    const auto& reports = state_->recording.segments[segment_];
    if (next_ >= reports.size()) {
      const bool last = segment_ + 1 >= state_->recording.segments.size();
      if (last) {
        {
          const std::lock_guard lock(state_->mutex);
          state_->last_segment_done = true;
        }
        std::this_thread::sleep_for(timeout);  // a device with nothing to say blocks until the timeout
        return 0;
      }
      throw TransportError(info().path + ": device disconnected (recorded)");
    }
    const auto& r = reports[next_];
    if (state_->paced) {
      const auto due = next_due_ + std::chrono::microseconds(r.delay_us);
      if (due > std::chrono::steady_clock::now() + timeout) {
        std::this_thread::sleep_for(timeout);
        return 0;
      }
      std::this_thread::sleep_until(due);
      next_due_ = due;
    }
    ++next_;
    // hidraw hands over at most the buffer's length; longer reports are cut as the kernel cuts them.
    const std::size_t n = std::min(buffer.size(), r.bytes.size());
    std::copy_n(r.bytes.begin(), n, buffer.begin());
    return n;
  }

  std::size_t get_feature_report(std::span<std::uint8_t> buffer) override {
    const auto& features = state_->recording.feature_reports;
    const auto it = features.find(buffer[0]);
    if (it == features.end())
      throw TransportError(info().path + ": feature report " + std::to_string(buffer[0]) + " is not in the recording");
    const std::size_t n = std::min(buffer.size(), it->second.size());
    std::copy_n(it->second.begin(), n, buffer.begin());
    return n;
  }

  void send_feature_report(std::span<const std::uint8_t> report) override {
    const std::lock_guard lock(state_->mutex);
    state_->sent.emplace_back(report.begin(), report.end());
  }

 private:
  std::shared_ptr<HidPlayback::State> state_;
  std::size_t segment_;
  std::size_t next_ = 0;
  std::chrono::steady_clock::time_point next_due_;
};

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace

std::vector<std::uint8_t> parse_hex_bytes(const std::string& text) {
  std::vector<std::uint8_t> out;
  std::size_t i = 0;
  while (i < text.size()) {
    if (std::isspace(static_cast<unsigned char>(text[i]))) {
      ++i;
      continue;
    }
    const int hi = hex_digit(text[i]);
    const int lo = i + 1 < text.size() ? hex_digit(text[i + 1]) : -1;
    if (hi < 0 || lo < 0 || (i + 2 < text.size() && !std::isspace(static_cast<unsigned char>(text[i + 2]))))
      throw std::invalid_argument("'" + text.substr(i, 3) + "' is not a hex byte");
    out.push_back(static_cast<std::uint8_t>(hi * 16 + lo));
    i += 2;
  }
  return out;
}

HidRecording parse_hid_recording(const std::string& text, const std::string& name) {
  HidRecording rec;
  rec.device.path = "/dev/hidraw-recording";
  rec.segments.emplace_back();
  std::istringstream in(text);
  std::string line;
  int number = 0;
  auto fail = [&](const std::string& why) {
    throw std::runtime_error(name + ":" + std::to_string(number) + ": " + why);
  };
  while (std::getline(in, line)) {
    ++number;
    line = trim(line);
    if (number == 1) {
      if (line != "# imud hid recording v1") fail("not an imud HID recording (first line must be '# imud hid recording v1')");
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    const auto space = line.find(' ');
    const std::string keyword = line.substr(0, space);
    const std::string rest = space == std::string::npos ? "" : trim(line.substr(space + 1));
    try {
      if (keyword == "device") {
        std::istringstream fields(rest);
        std::string kv;
        while (fields >> kv) {
          const auto eq = kv.find('=');
          if (eq == std::string::npos) fail("device: '" + kv + "' is not KEY=VALUE");
          const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
          if (key == "vid") rec.device.vendor_id = static_cast<std::uint16_t>(std::stoul(value, nullptr, 16));
          else if (key == "pid") rec.device.product_id = static_cast<std::uint16_t>(std::stoul(value, nullptr, 16));
          else if (key == "serial") rec.device.serial_number = value;
          else if (key == "path") rec.device.path = value;
          else if (key == "bus") {
            if (value == "usb") rec.device.bus = HidBus::usb;
            else if (value == "bluetooth") rec.device.bus = HidBus::bluetooth;
            else if (value == "i2c") rec.device.bus = HidBus::i2c;
            else fail("device: bus=" + value + " (usb, bluetooth or i2c)");
          } else if (key == "product") {
            std::string product = value, word;
            while (fields >> word) product += " " + word;  // the product name runs to the end of the line
            rec.device.product = product;
          } else {
            fail("device: unknown key '" + key + "'");
          }
        }
      } else if (keyword == "descriptor") {
        const auto bytes = parse_hex_bytes(rest);
        rec.device.report_descriptor.insert(rec.device.report_descriptor.end(), bytes.begin(), bytes.end());
      } else if (keyword == "feature") {
        auto bytes = parse_hex_bytes(rest);
        if (bytes.empty()) fail("feature: no bytes");
        const std::uint8_t id = bytes[0];
        rec.feature_reports[id] = std::move(bytes);
      } else if (keyword == "input") {
        const auto gap = rest.find(' ');
        RecordedReport r;
        std::size_t used = 0;
        r.delay_us = std::stoll(rest.substr(0, gap), &used);
        if (used != rest.substr(0, gap).size() || r.delay_us < 0) fail("input: delay must be a whole number of µs");
        r.bytes = parse_hex_bytes(gap == std::string::npos ? "" : rest.substr(gap + 1));
        if (r.bytes.empty()) fail("input: no bytes");
        rec.segments.back().push_back(std::move(r));
      } else if (keyword == "gone") {
        rec.segments.emplace_back();
      } else {
        fail("unknown line '" + keyword + "' (device, descriptor, feature, input, gone)");
      }
    } catch (const std::invalid_argument& e) {
      fail(e.what());
    } catch (const std::out_of_range& e) {
      fail(e.what());
    }
  }
  if (number == 0) fail("empty file");
  return rec;
}

HidRecording read_hid_recording(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open HID recording " + path);
  std::stringstream text;
  text << in.rdbuf();
  return parse_hid_recording(text.str(), path);
}

HidPlayback::HidPlayback(HidRecording recording, bool paced) : state_(std::make_shared<State>()) {
  state_->recording = std::move(recording);
  state_->paced = paced;
}

std::function<std::unique_ptr<HidDevice>(const HidTarget&)> HidPlayback::opener() {
  auto state = state_;
  return [state](const HidTarget&) -> std::unique_ptr<HidDevice> {
    const std::lock_guard lock(state->mutex);
    ++state->open_attempts;
    if (state->next_segment >= state->recording.segments.size())
      throw TransportError(state->recording.device.path + ": no such device (recording over)");
    if (state->absent_once) {
      state->absent_once = false;
      throw TransportError(state->recording.device.path + ": no such device (recorded unplug)");
    }
    const std::size_t segment = state->next_segment++;
    state->absent_once = true;  // armed for the next open, which only happens after this one is gone
    return std::make_unique<PlaybackDevice>(state, segment);
  };
}

bool HidPlayback::finished() const {
  const std::lock_guard lock(state_->mutex);
  return state_->last_segment_done;
}

std::vector<std::vector<std::uint8_t>> HidPlayback::sent_feature_reports() const {
  const std::lock_guard lock(state_->mutex);
  return state_->sent;
}

int HidPlayback::open_attempts() const {
  const std::lock_guard lock(state_->mutex);
  return state_->open_attempts;
}

}  // namespace imud::drivers::hid
