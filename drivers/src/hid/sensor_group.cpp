#include "imud/drivers/hid/sensor_group.hpp"

#include "hid/hid_sensor.hpp"
#include "imud/drivers/hid/report_descriptor.hpp"
#include "steady_now.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <iterator>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

namespace imud::drivers::hid {

namespace {

struct Candidate {
  const HidDeviceInfo* device = nullptr;
  sensor::SensorQuantities quantities;
  std::set<std::uint8_t> report_ids;
  bool numbered = false;
};

std::optional<Candidate> as_candidate(const HidDeviceInfo& d) {
  if (d.report_descriptor.empty()) return std::nullopt;
  try {
    const auto descriptor = parse_report_descriptor(d.report_descriptor);
    Candidate c{&d, sensor::sensor_quantities(descriptor), {}, descriptor.uses_report_ids};
    if (!c.quantities.any()) return std::nullopt;
    for (const auto type : {ReportType::input, ReportType::output, ReportType::feature})
      for (const auto id : descriptor.report_ids(type)) c.report_ids.insert(id);
    return c;
  } catch (const DescriptorError&) {
    return std::nullopt;
  }
}

std::string what_it_is(const sensor::SensorQuantities& q) {
  std::string s;
  for (const auto& [has, name] : {std::pair{q.gyro, "gyrometer"}, std::pair{q.accel, "accelerometer"},
                                  std::pair{q.mag, "compass"}})
    if (has) s += (s.empty() ? "" : " + ") + std::string(name);
  return s;
}

class SensorGroupDevice final : public HidDevice {
 public:
  SensorGroupDevice(HidDeviceInfo info, std::vector<std::unique_ptr<HidDevice>> members,
                    std::map<std::uint8_t, std::size_t> owners)
      : info_(std::move(info)), members_(std::move(members)), owners_(std::move(owners)) {}

  ~SensorGroupDevice() override {
    stop_ = true;
    for (auto& t : threads_) t.join();
  }
  SensorGroupDevice(const SensorGroupDevice&) = delete;
  SensorGroupDevice& operator=(const SensorGroupDevice&) = delete;

  const HidDeviceInfo& info() const override { return info_; }

  std::size_t read_input_report(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) override {
    if (threads_.empty())
      for (std::size_t i = 0; i < members_.size(); ++i) threads_.emplace_back([this, i] { pump(i); });
    std::unique_lock lock(mutex_);
    arrived_.wait_for(lock, timeout, [this] { return !queue_.empty() || error_; });
    if (queue_.empty()) {
      if (error_) throw TransportError(*error_);
      return 0;
    }
    Report r = std::move(queue_.front());
    queue_.pop_front();
    last_receive_ns_ = r.receive_ns;
    const std::size_t n = std::min(buffer.size(), r.bytes.size());
    std::copy_n(r.bytes.begin(), n, buffer.begin());
    return n;
  }

  std::optional<std::int64_t> receive_ns_of_last_report() const override { return last_receive_ns_; }

  std::size_t get_feature_report(std::span<std::uint8_t> buffer) override { return owner(buffer[0]).get_feature_report(buffer); }
  void send_feature_report(std::span<const std::uint8_t> report) override { owner(report[0]).send_feature_report(report); }
  // A sensor hub's members take no output reports; the group has no decoder that writes one.
  void write_output_report(std::span<const std::uint8_t> report) override {
    throw TransportError(info_.path + ": a sensor group takes no output report (" + std::to_string(report[0]) + ")");
  }

 private:
  struct Report {
    std::int64_t receive_ns = 0;
    std::vector<std::uint8_t> bytes;
  };
  // A reader that stops reading would otherwise let the members fill memory; the oldest go first.
  static constexpr std::size_t kMaxQueued = 4096;

  HidDevice& owner(std::uint8_t id) {
    const auto it = owners_.find(id);
    if (it == owners_.end()) throw TransportError(info_.path + ": no member of the group has report " + std::to_string(id));
    return *members_[it->second];
  }

  void pump(std::size_t i) {
    std::vector<std::uint8_t> buffer(16384);  // hidraw's largest report
    while (!stop_) {
      std::size_t n = 0;
      try {
        n = members_[i]->read_input_report(buffer, std::chrono::milliseconds(50));
      } catch (const TransportError& e) {
        const std::lock_guard lock(mutex_);
        if (!error_) error_ = e.what();
        arrived_.notify_all();
        return;
      }
      if (n == 0) continue;
      const std::int64_t t = members_[i]->receive_ns_of_last_report().value_or(steady_now_ns());
      const std::lock_guard lock(mutex_);
      if (queue_.size() >= kMaxQueued) queue_.pop_front();
      // In receive order: another member's thread may have stamped an earlier report later.
      auto at = queue_.end();
      while (at != queue_.begin() && std::prev(at)->receive_ns > t) --at;
      queue_.insert(at, Report{t, std::vector<std::uint8_t>(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(n))});
      arrived_.notify_one();
    }
  }

  HidDeviceInfo info_;
  std::vector<std::unique_ptr<HidDevice>> members_;
  std::map<std::uint8_t, std::size_t> owners_;
  std::vector<std::thread> threads_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::deque<Report> queue_;
  std::optional<std::string> error_;
  std::optional<std::int64_t> last_receive_ns_;
};

}  // namespace

SensorGroup find_sensor_group(const HidDeviceInfo& device, const std::vector<HidDeviceInfo>& present) {
  SensorGroup alone{{device}, device, {}};
  const auto self = as_candidate(device);
  if (!self || device.parent.empty()) return alone;
  std::vector<Candidate> members;
  for (const auto& d : present) {
    if (d.parent != device.parent) continue;
    if (d.path == device.path) {
      members.push_back(*self);
      continue;
    }
    if (auto c = as_candidate(d)) members.push_back(std::move(*c));
  }
  if (std::none_of(members.begin(), members.end(), [&](const Candidate& c) { return c.device->path == device.path; }))
    members.insert(members.begin(), *self);
  if (members.size() < 2) return alone;
  const std::string where = "the " + std::to_string(members.size()) + " sensors of " + device.parent;
  int gyros = 0, accels = 0, mags = 0;
  for (const auto& c : members) {
    gyros += c.quantities.gyro;
    accels += c.quantities.accel;
    mags += c.quantities.mag;
    if (!c.numbered) {
      alone.note = where + " are not joined: " + c.device->path + " does not number its reports";
      return alone;
    }
  }
  if (gyros != 1 || accels > 1 || mags > 1) {
    alone.note = where + " are not joined: " +
                 (gyros == 0 ? std::string("none has a gyrometer")
                             : "they hold " + std::to_string(gyros) + " gyrometers, " + std::to_string(accels) +
                                   " accelerometers and " + std::to_string(mags) +
                                   " compasses, more than one of a kind (which belongs to which?)");
    return alone;
  }
  std::set<std::uint8_t> ids;
  for (const auto& c : members)
    for (const auto id : c.report_ids)
      if (!ids.insert(id).second) {
        alone.note = where + " are not joined: report id " + std::to_string(id) + " is used twice";
        return alone;
      }
  std::stable_partition(members.begin(), members.end(), [](const Candidate& c) { return c.quantities.gyro; });
  SensorGroup group;
  group.merged = *members.front().device;
  group.merged.path.clear();
  group.merged.report_descriptor.clear();
  std::string parts;
  for (const auto& c : members) {
    group.members.push_back(*c.device);
    group.merged.path += (group.merged.path.empty() ? "" : "+") + c.device->path;
    group.merged.report_descriptor.insert(group.merged.report_descriptor.end(), c.device->report_descriptor.begin(),
                                          c.device->report_descriptor.end());
    parts += (parts.empty() ? "" : ", ") + what_it_is(c.quantities) + " " + c.device->path;
  }
  group.note = "one IMU from " + where + ": " + parts;
  return group;
}

std::unique_ptr<HidDevice> open_sensor_group(const SensorGroup& group, const MemberOpener& open) {
  std::vector<std::unique_ptr<HidDevice>> members;
  std::map<std::uint8_t, std::size_t> owners;
  for (std::size_t i = 0; i < group.members.size(); ++i) {
    members.push_back(open(group.members[i]));
    const auto descriptor = parse_report_descriptor(group.members[i].report_descriptor);
    for (const auto type : {ReportType::input, ReportType::output, ReportType::feature})
      for (const auto id : descriptor.report_ids(type)) owners.emplace(id, i);
  }
  return std::make_unique<SensorGroupDevice>(group.merged, std::move(members), std::move(owners));
}

}  // namespace imud::drivers::hid
