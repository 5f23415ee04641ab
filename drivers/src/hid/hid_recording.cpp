#include "imud/drivers/hid/hid_recording.hpp"
#include "steady_now.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace imud::drivers::hid {

struct HidPlayback::State {
  HidRecording recording;
  std::optional<double> speed;
  mutable std::mutex mutex;
  std::size_t next_segment = 0;
  bool absent_once = false;  // the attempt after a `gone` finds nothing
  bool last_segment_done = false;
  int open_attempts = 0;
  std::vector<std::vector<std::uint8_t>> sent;
  std::vector<std::vector<std::uint8_t>> written;  // output reports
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
    if (state_->speed) {
      const auto due = next_due_ + std::chrono::microseconds(
                                       static_cast<std::int64_t>(static_cast<double>(r.delay_us) / *state_->speed));
      if (due > std::chrono::steady_clock::now() + timeout) {
        std::this_thread::sleep_for(timeout);
        return 0;
      }
      std::this_thread::sleep_until(due);
      next_due_ = due;
    }
    ++next_;
    last_receive_ns_ = r.receive_ns;
    // hidraw hands over at most the buffer's length; longer reports are cut as the kernel cuts them.
    const std::size_t n = std::min(buffer.size(), r.bytes.size());
    std::copy_n(r.bytes.begin(), n, buffer.begin());
    return n;
  }

  std::optional<std::int64_t> receive_ns_of_last_report() const override { return last_receive_ns_; }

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

  void write_output_report(std::span<const std::uint8_t> report) override {
    const std::lock_guard lock(state_->mutex);
    state_->written.emplace_back(report.begin(), report.end());
  }

 private:
  std::shared_ptr<HidPlayback::State> state_;
  std::size_t segment_;
  std::size_t next_ = 0;
  std::chrono::steady_clock::time_point next_due_;
  std::optional<std::int64_t> last_receive_ns_;
};

// Forwards everything; the feature reports read, the output reports written and every input report
// read (also those a decoder reads while it starts a device: command replies) go into the recording
// too, the input reports with the receive time the device loop then uses.
class RecordingDevice final : public HidDevice {
 public:
  RecordingDevice(std::unique_ptr<HidDevice> device, HidRecordingWriter& writer)
      : device_(std::move(device)), writer_(writer) {}
  const HidDeviceInfo& info() const override { return device_->info(); }
  std::size_t read_input_report(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) override {
    const std::size_t n = device_->read_input_report(buffer, timeout);
    if (n == 0) return 0;
    last_receive_ns_ = device_->receive_ns_of_last_report().value_or(steady_now_ns());
    writer_.input(*last_receive_ns_, buffer.first(std::min(n, buffer.size())));
    return n;
  }
  std::optional<std::int64_t> receive_ns_of_last_report() const override { return last_receive_ns_; }
  void write_output_report(std::span<const std::uint8_t> report) override {
    device_->write_output_report(report);
    writer_.output(report);
  }
  std::size_t get_feature_report(std::span<std::uint8_t> buffer) override {
    const std::size_t n = device_->get_feature_report(buffer);
    writer_.feature(buffer.first(std::min(n, buffer.size())));
    return n;
  }
  void send_feature_report(std::span<const std::uint8_t> report) override { device_->send_feature_report(report); }

 private:
  std::unique_ptr<HidDevice> device_;
  HidRecordingWriter& writer_;
  std::optional<std::int64_t> last_receive_ns_;
};

// A `device` line value: one token (the product, last, may hold spaces).
std::string token(std::string s) {
  for (auto& c : s)
    if (std::isspace(static_cast<unsigned char>(c)) || c == '=') c = '_';
  return s;
}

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
  bool seen_reports = false;
  auto fail = [&](const std::string& why) {
    throw std::runtime_error(name + ":" + std::to_string(number) + ": " + why);
  };
  while (std::getline(in, line)) {
    ++number;
    line = trim(line);
    if (number == 1) {
      if (line != kHidRecordingHeader)
        fail("not an imud HID recording (first line must be '" + std::string(kHidRecordingHeader) + "')");
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    const auto space = line.find(' ');
    const std::string keyword = line.substr(0, space);
    const std::string rest = space == std::string::npos ? "" : trim(line.substr(space + 1));
    try {
      // A recording that goes on after its source was created again (imud reopening a device)
      // repeats the header, device and descriptor: the first ones stand.
      if (seen_reports && (keyword == "device" || keyword == "descriptor")) continue;
      if (keyword == "input" || keyword == "gone") seen_reports = true;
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
            else if (value == "spi") rec.device.bus = HidBus::spi;
            else if (value == "unknown") rec.device.bus = HidBus::unknown;
            else fail("device: bus=" + value + " (usb, bluetooth, i2c, spi or unknown)");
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
        std::string bytes = gap == std::string::npos ? "" : trim(rest.substr(gap + 1));
        if (bytes.starts_with("at=")) {
          const auto end = bytes.find(' ');
          const std::string at = bytes.substr(3, end == std::string::npos ? std::string::npos : end - 3);
          std::size_t at_used = 0;
          r.receive_ns = std::stoll(at, &at_used);
          if (at_used != at.size()) fail("input: at= must be a whole number of ns");
          bytes = end == std::string::npos ? "" : bytes.substr(end + 1);
        }
        r.bytes = parse_hex_bytes(bytes);
        if (r.bytes.empty()) fail("input: no bytes");
        rec.segments.back().push_back(std::move(r));
      } else if (keyword == "output") {
        auto bytes = parse_hex_bytes(rest);
        if (bytes.empty()) fail("output: no bytes");
        rec.output_reports.push_back(std::move(bytes));
      } else if (keyword == "gone") {
        rec.segments.emplace_back();
      } else {
        fail("unknown line '" + keyword + "' (device, descriptor, feature, input, output, gone)");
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

HidPlayback::HidPlayback(HidRecording recording, std::optional<double> speed) : state_(std::make_shared<State>()) {
  state_->recording = std::move(recording);
  state_->speed = speed;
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

std::vector<std::vector<std::uint8_t>> HidPlayback::written_output_reports() const {
  const std::lock_guard lock(state_->mutex);
  return state_->written;
}

int HidPlayback::open_attempts() const {
  const std::lock_guard lock(state_->mutex);
  return state_->open_attempts;
}


std::string hex_bytes(std::span<const std::uint8_t> bytes) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s;
  s.reserve(bytes.size() * 3);
  for (const auto b : bytes) {
    if (!s.empty()) s += ' ';
    s += kDigits[b >> 4];
    s += kDigits[b & 0xF];
  }
  return s;
}

bool is_hid_recording(const std::string& path) {
  std::ifstream in(path);
  std::string first;
  return in && std::getline(in, first) && trim(first) == kHidRecordingHeader;
}

HidRecordingWriter::HidRecordingWriter(Sink sink, std::string uri) : sink_(std::move(sink)), uri_(std::move(uri)) {}

void HidRecordingWriter::emit(std::int64_t receive_ns, const std::string& text) {
  sink_(receive_ns, std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

void HidRecordingWriter::opened(const HidDeviceInfo& d) {
  if (started_) return;
  started_ = true;
  char ids[32];
  std::snprintf(ids, sizeof ids, "vid=%04x pid=%04x", d.vendor_id, d.product_id);
  std::string text = std::string(kHidRecordingHeader) + "\n# recorded by imud from " + uri_ + "\ndevice " + ids +
                     " bus=" + std::string(to_string(d.bus)) + " path=" + token(d.path);
  if (!d.serial_number.empty()) text += " serial=" + token(d.serial_number);
  if (!d.product.empty()) text += " product=" + d.product;
  text += "\n";
  if (!d.report_descriptor.empty()) text += "descriptor " + hex_bytes(d.report_descriptor) + "\n";
  emit(0, text);
}

void HidRecordingWriter::feature(std::span<const std::uint8_t> report) {
  if (report.empty()) return;
  emit(0, "feature " + hex_bytes(report) + "\n");
}

void HidRecordingWriter::input(std::int64_t receive_ns, std::span<const std::uint8_t> report) {
  if (report.empty()) return;
  // The delay, in whole µs, is what paced playback waits; at= gives the decoder its receive time back.
  const std::int64_t delay_us = last_receive_ns_ ? std::max<std::int64_t>(0, (receive_ns - *last_receive_ns_) / 1000) : 0;
  last_receive_ns_ = receive_ns;
  emit(receive_ns, "input " + std::to_string(delay_us) + " at=" + std::to_string(receive_ns) + " " + hex_bytes(report) + "\n");
}

void HidRecordingWriter::output(std::span<const std::uint8_t> report) {
  if (report.empty()) return;
  emit(0, "output " + hex_bytes(report) + "\n");
}

void HidRecordingWriter::gone() { emit(0, "gone\n"); }

std::unique_ptr<HidDevice> recording_device(std::unique_ptr<HidDevice> device, HidRecordingWriter& writer) {
  return std::make_unique<RecordingDevice>(std::move(device), writer);
}

}  // namespace imud::drivers::hid
