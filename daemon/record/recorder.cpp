#include "recorder.hpp"

#include "named_logs.hpp"

#include "imud/drivers/hid/hid_recording.hpp"
#include "imud/drivers/raw_capture.hpp"

#include <spdlog/spdlog.h>

#include <cerrno>
#include <cstring>
#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace imud::daemon {

namespace fs = std::filesystem;

std::string recording_dir_name(const std::string& device_path) {
  std::string out;
  for (const char c : device_path) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                      c == '_' || c == '.';
    out += keep ? c : '_';
  }
  if (out.empty() || out == "." || out == "..") out = "device";
  return out;
}

DeviceRecorder::DeviceRecorder(const std::string& dir, const std::string& device_path, const std::string& uri)
    : directory_((fs::path(dir) / recording_dir_name(device_path)).string()), uri_(uri) {
  std::error_code ec;
  fs::create_directories(directory_, ec);
  if (ec) throw std::runtime_error("record: cannot create " + directory_ + ": " + ec.message());
  const fs::path csv = fs::path(directory_) / "imu.csv";
  const fs::path tum = fs::path(directory_) / "estimate.tum";
  if (fs::exists(csv) || fs::exists(tum))
    throw std::runtime_error("record: " + directory_ + " already holds a recording; choose another --record DIR");
  samples_ = std::make_unique<formats::EurocCsvWriter>(csv.string(), /*with_mag=*/true);
  estimates_ = std::make_unique<formats::TumWriter>(
      tum.string(), "imud estimates of " + device_path + " (" + uri + "), q_world_body with world ENU");
}

DeviceRecorder::~DeviceRecorder() { close(); }

void DeviceRecorder::write(const fusion::ImuSample& sample, const std::optional<fusion::Estimate>& estimate) {
  if (!samples_) return;
  samples_->write(sample);
  if (estimate) estimates_->write(formats::TumPose{estimate->timestamp_ns, Eigen::Vector3d::Zero(), estimate->q_world_body});
}

void DeviceRecorder::write_raw(std::int64_t receive_ns, std::span<const std::uint8_t> bytes) {
  if (!samples_) return;
  if (!raw_) {
    // A HID source hands over its recording already as text (drivers/hid/hid_recording.hpp), its
    // header first: that is stored as it is.
    const std::string_view hid_header = drivers::hid::kHidRecordingHeader;
    raw_is_hid_text_ = bytes.size() >= hid_header.size() &&
                       std::equal(hid_header.begin(), hid_header.end(), bytes.begin());
    raw_name_ = raw_is_hid_text_ ? "raw.hidrec" : "raw.bin";
    const std::string path = (fs::path(directory_) / raw_name_).string();
    raw_.reset(std::fopen(path.c_str(), "wb"));
    if (!raw_) return fail("cannot create " + raw_name_);
    if (!raw_is_hid_text_) {
      const std::string header = drivers::raw_capture_header(uri_);
      if (std::fwrite(header.data(), 1, header.size(), raw_.get()) != header.size())
        return fail("writing raw.bin failed");
    }
  }
  if (raw_is_hid_text_) {
    if (std::fwrite(bytes.data(), 1, bytes.size(), raw_.get()) != bytes.size()) fail("writing raw.hidrec failed");
    return;
  }
  raw_record_.clear();
  drivers::append_raw_record(raw_record_, receive_ns, bytes);
  if (std::fwrite(raw_record_.data(), 1, raw_record_.size(), raw_.get()) != raw_record_.size())
    fail("writing raw.bin failed");
}

void DeviceRecorder::flush() {
  if (!samples_) return;
  // The streams buffer, so a full disk shows here (or in a raw write), not in write().
  if (!samples_->flush()) return fail("writing imu.csv failed");
  if (!estimates_->flush()) return fail("writing estimate.tum failed");
  if (raw_ && std::fflush(raw_.get()) != 0) fail("writing " + raw_name_ + " failed");
}

void DeviceRecorder::fail(const std::string& what) {
  const int error = errno;
  daemon_log()->error("record: {}: {}: {}; recording of this device stopped (what was written before is kept), "
                      "it goes on streaming",
                      directory_, what, error != 0 ? std::strerror(error) : "unknown error");
  // Closing flushes once more; that may fail the same way and is not reported twice.
  samples_.reset();
  estimates_.reset();
  raw_.reset();
}

void DeviceRecorder::close() {
  samples_.reset();  // the writers flush in their destructors
  estimates_.reset();
  raw_.reset();
}

Recorder::Recorder(const std::string& dir, const std::vector<std::string>& device_paths,
                   const std::vector<std::string>& uris, std::size_t queue_limit)
    : queue_limit_(std::max<std::size_t>(queue_limit, 1)) {
  for (std::size_t i = 0; i < device_paths.size(); ++i)
    devices_.push_back(std::make_unique<DeviceRecorder>(dir, device_paths[i], uris.at(i)));
}

Recorder::~Recorder() { stop(); }

std::vector<std::string> Recorder::directories() const {
  std::vector<std::string> out;
  for (const auto& d : devices_) out.push_back(d->directory());
  return out;
}

void Recorder::start() {
  if (writer_.joinable() || stopped_) return;
  writer_ = std::thread([this] { write_loop(); });
}

void Recorder::set_device(std::size_t device, const DeviceInfo& info) { (void)device, (void)info; }

void Recorder::publish(std::size_t device, std::shared_ptr<const ReportBatch> batch) {
  if (batch->empty()) return;
  Entry e;
  e.device = device;
  e.reports = std::move(batch);
  push(std::move(e));
}

void Recorder::record_raw(std::size_t device, std::int64_t receive_ns, std::span<const std::uint8_t> bytes) {
  Entry e;
  e.device = device;
  e.receive_ns = receive_ns;
  e.raw.assign(bytes.begin(), bytes.end());
  push(std::move(e));
}

void Recorder::push(Entry entry) {
  {
    const std::lock_guard lock(mutex_);
    if (stopping_) return;
    if (queue_.size() >= queue_limit_) {
      ++dropped_;
      if (drop_log_.allow())
        daemon_log()->warn("record: the disk is too slow, queue of {} full: {} batches or raw chunks not recorded so "
                           "far{}",
                           queue_limit_, dropped_, drop_log_.not_logged());
      return;
    }
    queue_.push_back(std::move(entry));
  }
  work_cv_.notify_one();
}

bool Recorder::wait_for_room(std::chrono::steady_clock::time_point deadline, const std::atomic<bool>& stop) {
  std::unique_lock lock(mutex_);
  const auto has_room = [&] { return queue_.size() <= queue_limit_ / 2 || stopping_; };
  constexpr auto kStopCheck = std::chrono::milliseconds(100);
  while (!has_room() && !stop && std::chrono::steady_clock::now() < deadline)
    room_cv_.wait_until(lock, std::min(deadline, std::chrono::steady_clock::now() + kStopCheck));
  return has_room();
}

void Recorder::write_loop() {
  auto last_flush = std::chrono::steady_clock::now();
  bool unflushed = false;
  std::deque<Entry> work;
  for (;;) {
    bool stopping = false;
    {
      std::unique_lock lock(mutex_);
      work_cv_.wait_for(lock, kFlushInterval, [&] { return !queue_.empty() || stopping_; });
      work.swap(queue_);
      stopping = stopping_;
    }
    room_cv_.notify_all();
    for (const Entry& e : work) write(e);
    unflushed = unflushed || !work.empty();
    work.clear();
    const auto now = std::chrono::steady_clock::now();
    if (unflushed && now - last_flush >= kFlushInterval) {
      for (const auto& d : devices_) d->flush();
      last_flush = now;
      unflushed = false;
    }
    if (stopping) return;
  }
}

void Recorder::write(const Entry& e) {
  if (e.device >= devices_.size()) return;
  DeviceRecorder& d = *devices_[e.device];
  if (!e.reports) return d.write_raw(e.receive_ns, e.raw);
  for (const Report& r : *e.reports) d.write(r.sample, r.estimate);
}

void Recorder::stop() {
  if (stopped_) return;
  stopped_ = true;
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  work_cv_.notify_one();
  room_cv_.notify_all();
  if (writer_.joinable()) {
    writer_.join();  // it writes what was queued first
  } else {
    for (const Entry& e : queue_) write(e);  // never started
    queue_.clear();
  }
  for (const auto& d : devices_) d->close();
  if (dropped_ > 0)
    daemon_log()->warn("record: {} batches or raw chunks were not recorded (the disk was too slow)", dropped_);
}

std::uint64_t Recorder::dropped() const {
  const std::lock_guard lock(mutex_);
  return dropped_;
}

std::size_t Recorder::queued() const {
  const std::lock_guard lock(mutex_);
  return queue_.size();
}

}  // namespace imud::daemon
