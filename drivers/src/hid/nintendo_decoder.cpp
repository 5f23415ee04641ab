// Nintendo Switch Pro Controller and Joy-Con as a ReportDecoder: after every open the USB handshake,
// the IMU calibration from SPI flash, the IMU switched on and the 0x30 report mode chosen, all as
// output reports answered by input reports; then three samples from every 0x30 report.
//
// Sample times: the report's timer byte is not used. Its unit is undocumented (bluetooth_hid_notes.md:
// "Increments very fast. Can be used to estimate excess Bluetooth latency") and its 8 bits wrap
// within a second, so it cannot place a sample in time. The host receive time of the report is
// what there is. HostTimeSmoother fits the report period to the arrivals and takes out the jitter
// (Bluetooth's above all); the newest of a report's three frames gets the report's smoothed time,
// the others a third of the fitted period apart (5 ms when the controller reports every 15 ms,
// imu_sensor_notes.md: "1st sample 0ms, 2nd 5ms, 3rd 10ms"), never going backwards.

#include "hid/nintendo.hpp"
#include "imud/drivers/hid/report_decoder.hpp"
#include "imud/drivers/host_time_smoother.hpp"
#include "imud/drivers/log_budget.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <optional>

namespace imud::drivers::hid {

namespace {

namespace nin = nintendo;
using namespace std::chrono_literals;

// Looked up at each use (a line at most every 10 s), so a logger "hid" registered later is used
// (hid_source.cpp's hid_log() keeps the first it finds).
std::shared_ptr<spdlog::logger> hid_log_now() {
  auto l = spdlog::get("hid");
  return l ? l : spdlog::default_logger();
}

std::string hex(std::span<const std::uint8_t> b, std::size_t most = 8) {
  std::string s;
  char two[4];
  for (std::size_t i = 0; i < std::min(b.size(), most); ++i) {
    std::snprintf(two, sizeof two, "%s%02x", i ? " " : "", b[i]);
    s += two;
  }
  if (b.size() > most) s += " …";
  return s;
}

std::string hex_id(std::uint8_t id) {
  char s[8];
  std::snprintf(s, sizeof s, "0x%02X", id);
  return s;
}

nin::Model model_of(std::uint16_t product_id) {
  if (product_id == nin::kJoyConLeftProductId) return nin::Model::joycon_left;
  if (product_id == nin::kJoyConRightProductId) return nin::Model::joycon_right;
  return nin::Model::pro_controller;
}

// A reply takes ~30 ms (SDL's hidapi driver measures that); a device that has not answered in
// kReplyWait is asked again, kTries times in all.
constexpr auto kReplyWait = 100ms;
constexpr int kTries = 3;

class NintendoDecoder final : public ReportDecoder {
 public:
  explicit NintendoDecoder(const HidDeviceInfo& d) : model_(model_of(d.product_id)), usb_(d.bus == HidBus::usb) {}
  std::string_view name() const override { return "nintendo"; }

  std::vector<std::string> start(HidDevice& device) override {
    calibration_ = nin::nominal_calibration();
    smoother_.reset();
    last_sample_ns_.reset();
    pending_.clear();
    simple_reports_ = other_reports_ = 0;
    std::vector<std::string> notes;
    if (usb_) {
      // USB-HID-Notes.md: 0x80 0x02 handshakes with the controller's radio chip (answered 0x81 0x02);
      // 0x80 0x04 keeps it on USB "without any timeouts" (no answer of its own).
      if (!usb_command(device, nin::kUsbHandshake))
        notes.push_back("USB handshake 0x80 0x02 unanswered (no 0x81 0x02 in " + std::to_string(kTries) +
                        " tries); going on");
      device.write_output_report(nin::usb_command_report(nin::kUsbForceUsb));
    }
    notes.push_back(read_calibration(device));
    const std::uint8_t enable[1] = {0x01};
    if (!subcommand(device, nin::kSubcommandEnableImu, enable))
      notes.push_back("subcommand 0x40 (enable IMU) not acknowledged: " + last_problem_);
    const std::uint8_t full_mode[1] = {nin::kFullReportId};
    if (!subcommand(device, nin::kSubcommandSetInputMode, full_mode))
      notes.push_back("subcommand 0x03 (input report mode 0x30) not acknowledged: " + last_problem_ +
                      "; a controller left in simple HID mode (0x3F) sends no IMU data");
    return notes;
  }

  Decoded<bool> decode(std::span<const std::uint8_t> report, std::int64_t host_ns, fusion::ImuSample& sample) override {
    const auto r = nin::decode_full_report(report, calibration_, model_);
    if (!r) {
      if (r.error() == DecodeError::unsupported_message) unusable(report);
      return r.error();
    }
    pending_.clear();
    // The report's time, smoothed, is its newest frame's; the frames before it are a third of the
    // fitted report period apart each (5 ms at the notes' 15 ms; 15 ms until two reports are in).
    const std::int64_t report_ns = smoother_.smooth_ns(host_ns);
    const double period_ns = smoother_.period_ns() > 0 ? smoother_.period_ns()
                                                        : static_cast<double>(nin::kSamplesPerReport * nin::kSamplePeriodNs);
    for (std::size_t k = 0; k < nin::kSamplesPerReport; ++k) {
      const auto f = r->frames[k];
      fusion::ImuSample s;
      const double before_ns = static_cast<double>(nin::kSamplesPerReport - 1 - k) * period_ns /
                               static_cast<double>(nin::kSamplesPerReport);
      s.timestamp_ns = report_ns - std::llround(before_ns);
      if (last_sample_ns_) s.timestamp_ns = std::max(s.timestamp_ns, *last_sample_ns_ + 1);
      last_sample_ns_ = s.timestamp_ns;
      s.host_receive_ns = host_ns;
      s.gyro_rad_s = f.gyro_rad_s;
      s.accel_m_s2 = f.accel_m_s2;
      pending_.push_back(s);
    }
    return next_sample(sample);
  }

  bool next_sample(fusion::ImuSample& sample) override {
    if (pending_.empty()) return false;
    sample = pending_.front();
    pending_.pop_front();
    return true;
  }

 private:
  // A report the decoder cannot use: 0x3F means the controller is in simple HID mode (buttons
  // only), anything else is a kind it does not read. Counted and logged, at most one line per 10 s.
  void unusable(std::span<const std::uint8_t> report) {
    const bool simple = !report.empty() && report[0] == nin::kSimpleReportId;
    (simple ? simple_reports_ : other_reports_)++;
    if (!budget_.allow()) return;
    const auto left_out = budget_.take_suppressed();
    hid_log_now()->warn(
        "Nintendo {}: report {} ({} bytes: {}) not decoded: {}; {} simple-mode and {} other reports so far{}",
        nin::to_string(model_), report.empty() ? "(empty)" : hex_id(report[0]), report.size(), hex(report),
        simple ? "simple HID mode 0x3F carries buttons only, no IMU data (the controller did not take input "
                 "report mode 0x30)"
               : "only 0x30 reports carry IMU data",
        simple_reports_, other_reports_, left_out ? " (" + std::to_string(left_out) + " lines left out)" : "");
  }

  std::string read_calibration(HidDevice& device) {
    std::string factory_problem;
    std::optional<nin::ImuCalibration> factory;
    if (const auto bytes = spi_read(device, nin::kFactoryImuCalibrationAddress, nin::kImuCalibrationBytes)) {
      const auto c = nin::parse_imu_calibration(*bytes);
      if (c) factory = *c;
      else factory_problem = "factory calibration at 0x6020 unusable (" + std::string(to_string(c.error())) + ": " + hex(*bytes, 24) + ")";
    } else {
      factory_problem = "factory calibration at 0x6020 not read (" + last_problem_ + ")";
    }
    // The user's own calibration (System Settings) where its magic says there is one.
    const auto user = spi_read(device, nin::kUserImuCalibrationAddress, 2 + nin::kImuCalibrationBytes);
    std::string user_note;
    if (user && (*user)[0] == nin::kUserCalibrationMagic[0] && (*user)[1] == nin::kUserCalibrationMagic[1]) {
      const auto c = nin::parse_imu_calibration(std::span<const std::uint8_t>(*user).subspan(2));
      if (c) {
        calibration_ = *c;
        return "IMU calibration: the user's, from SPI flash 0x8028 (magic b2 a1 at 0x8026)";
      }
      user_note = "user calibration at 0x8028 unusable (" + std::string(to_string(c.error())) + ")";
    } else if (user) {
      user_note = "no user calibration (0x8026 reads " + hex(*user, 2) + ")";
    } else {
      user_note = "user calibration at 0x8026 not read (" + last_problem_ + ")";
    }
    if (factory) {
      calibration_ = *factory;
      return "IMU calibration: factory, from SPI flash 0x6020; " + user_note;
    }
    return "IMU calibration: nominal (4/16384 g, 936/13371 deg/s per count): " + factory_problem + "; " + user_note;
  }

  std::optional<std::vector<std::uint8_t>> spi_read(HidDevice& device, std::uint32_t address, std::size_t size) {
    const auto size8 = static_cast<std::uint8_t>(size);
    const auto args = nin::spi_read_arguments(address, size8);
    std::optional<std::vector<std::uint8_t>> out;
    const bool ok = subcommand(device, nin::kSubcommandSpiRead, args, [&](const nin::SubcommandReply& reply) {
      auto d = nin::spi_read_data(reply, address, size8);
      if (!d) {
        last_problem_ = "SPI reply " + std::string(to_string(d.error())) + ": " + hex(reply.data);
        return false;
      }
      out = std::move(*d);
      return true;
    });
    if (!ok) return std::nullopt;
    return out;
  }

  template <class Accept>
  bool subcommand(HidDevice& device, std::uint8_t id, std::span<const std::uint8_t> args, Accept accept) {
    last_problem_ = "no reply (report 0x21 for subcommand " + hex_id(id) + ") in " + std::to_string(kTries) + " tries";
    for (int attempt = 0; attempt < kTries; ++attempt) {
      device.write_output_report(nin::subcommand_report(packet_counter_++, id, args, usb_ ? 64 : 49));
      const auto deadline = std::chrono::steady_clock::now() + kReplyWait;
      while (true) {
        const auto n = read_until(device, deadline);
        if (n == 0) break;
        const auto r = nin::parse_subcommand_reply(std::span<const std::uint8_t>(buffer_).first(n));
        if (!r || r->subcommand != id) continue;  // 0x30 or 0x3F reports, or an older reply
        if (!r->acknowledged()) {
          last_problem_ = "NACK (ack byte " + hex_id(r->ack) + ")";
          break;
        }
        if (accept(*r)) return true;
        break;
      }
    }
    return false;
  }
  bool subcommand(HidDevice& device, std::uint8_t id, std::span<const std::uint8_t> args) {
    return subcommand(device, id, args, [](const nin::SubcommandReply&) { return true; });
  }

  bool usb_command(HidDevice& device, std::uint8_t command) {
    for (int attempt = 0; attempt < kTries; ++attempt) {
      device.write_output_report(nin::usb_command_report(command));
      const auto deadline = std::chrono::steady_clock::now() + kReplyWait;
      while (const auto n = read_until(device, deadline))
        if (n >= 2 && buffer_[0] == nin::kUsbCommandReplyId && buffer_[1] == command) return true;
    }
    return false;
  }

  // One input report into buffer_, or 0 once the deadline has passed (or the device had nothing).
  std::size_t read_until(HidDevice& device, std::chrono::steady_clock::time_point deadline) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left <= 0ms) return 0;
    return std::min(device.read_input_report(buffer_, left), buffer_.size());
  }

  nin::Model model_;
  bool usb_;
  nin::ImuCalibration calibration_ = nin::nominal_calibration();
  std::uint8_t packet_counter_ = 0;
  std::array<std::uint8_t, 512> buffer_{};
  std::string last_problem_;
  HostTimeSmoother smoother_;  // per report
  std::optional<std::int64_t> last_sample_ns_;
  std::deque<fusion::ImuSample> pending_;
  LogBudget budget_{1, std::chrono::seconds(10)};
  std::uint64_t simple_reports_ = 0, other_reports_ = 0;
};

}  // namespace

Claim claim_nintendo(const HidDeviceInfo& d) {
  if (d.vendor_id != nin::kNintendoVendorId) return {false, "not a Nintendo controller (057e:2006, 2007, 2009)"};
  if (d.product_id == nin::kChargingGripProductId)
    return {false, "the Joy-Con charging grip (057e:200e) is not read; connect the Joy-Con over Bluetooth"};
  if (d.product_id != nin::kJoyConLeftProductId && d.product_id != nin::kJoyConRightProductId &&
      d.product_id != nin::kProControllerProductId)
    return {false, "not a Nintendo controller (057e:2006, 2007, 2009)"};
  return {true, "Nintendo Switch " + std::string(nin::to_string(model_of(d.product_id))) + " over " +
                    (d.bus == HidBus::bluetooth ? "Bluetooth" : "USB") + " (report 0x30, 3 IMU samples each)"};
}

std::unique_ptr<ReportDecoder> make_nintendo_decoder(const HidDeviceInfo& d) {
  return std::make_unique<NintendoDecoder>(d);
}

}  // namespace imud::drivers::hid
