#pragma once
// Recording, per device, into DIR/<device>/ (PROTOCOL.md, "Recording layout"):
//   imu.csv        the samples as the device delivered them, EuRoC-style CSV with magnetometer columns
//   estimate.tum   the estimates, TUM trajectory (q_world_body, world ENU)
//   raw.bin        for byte-stream devices (serial): the raw bytes with receive timestamps, a raw
//                  capture (imud/drivers/raw_capture.hpp) that `replay:` decodes again; created
//                  on the first write_raw()
//   raw.hidrec     for HID devices instead: what the device delivered as a HID recording
//                  (imud/drivers/hid/hid_recording.hpp), which `replay:` plays back through the same
//                  decoders; the source hands it over as text, header first
// The reader threads only queue what is to be written (Recorder, a ReportSink): one writer thread
// does every fwrite and flushes at least every kFlushInterval, so a slow disk never stalls a device,
// a crash loses at most about a second, and a line cut short is dropped on replay.
// A write that fails (disk full, file system gone read-only, I/O error) ends the recording of that
// device, logged once with the reason: what was flushed before stays readable, and the device goes
// on streaming to clients. Nothing here throws after construction.

#include "report_sink.hpp"

#include "imud/drivers/log_budget.hpp"
#include "imud/formats/euroc_csv.hpp"
#include "imud/formats/tum_trajectory.hpp"
#include "imud/fusion/estimate.hpp"
#include "imud/fusion/imu_sample.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

namespace imud::daemon {

/// A directory name for a device path: letters, digits, '-', '_' and '.' kept, the rest '_'.
std::string recording_dir_name(const std::string& device_path);

/// One device's files. Not thread-safe: the Recorder's writer thread alone uses it.
class DeviceRecorder {
 public:
  /// Creates DIR/<device>/; throws std::runtime_error when it cannot, or when a recording is
  /// already there (imud never overwrites one).
  DeviceRecorder(const std::string& dir, const std::string& device_path, const std::string& uri);
  ~DeviceRecorder();
  DeviceRecorder(const DeviceRecorder&) = delete;
  DeviceRecorder& operator=(const DeviceRecorder&) = delete;

  void write(const fusion::ImuSample& sample, const std::optional<fusion::Estimate>& estimate);
  /// Raw bytes of a byte-stream device: one record per read, [int64 receive_ns][uint32 n][n bytes],
  /// little-endian, after a text header line.
  void write_raw(std::int64_t receive_ns, std::span<const std::uint8_t> bytes);
  void flush();
  /// Flushes and closes the files; later writes are ignored.
  void close();

  const std::string& directory() const { return directory_; }

 private:
  std::string directory_;
  std::string uri_;
  std::unique_ptr<formats::EurocCsvWriter> samples_;
  std::unique_ptr<formats::TumWriter> estimates_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> raw_{nullptr, &std::fclose};
  std::vector<std::uint8_t> raw_record_;  // one record, reused
  bool raw_is_hid_text_ = false;          // raw.hidrec: the chunks are written as they come
  std::string raw_name_ = "raw.bin";

  /// Stops recording after a failed write; `what` and errno say why.
  void fail(const std::string& what);
};

/// Every device's recording as one ReportSink. publish() and record_raw() take a lock and push into
/// a queue bounded in entries (a batch of reports, or one raw chunk); a full queue drops the new
/// entry and counts it (logged within a LogBudget, the total again at stop()), so the files then
/// have a gap, never a stalled device. An unpaced replay waits for room instead (wait_for_room),
/// so a replay is recorded whole. The writer thread writes and flushes; stop() writes what is
/// queued and closes the files.
class Recorder final : public ReportSink {
 public:
  // Entries: a live device's batch is one read (a few samples), so seconds of a slow disk; an
  // unpaced replay (64 reports a batch) waits at half of it, which bounds its memory to ~10 MB.
  static constexpr std::size_t kDefaultQueueLimit = 1024;
  static constexpr auto kFlushInterval = std::chrono::milliseconds(500);

  /// One DeviceRecorder per device (device_paths and uris are parallel); throws as DeviceRecorder.
  Recorder(const std::string& dir, const std::vector<std::string>& device_paths, const std::vector<std::string>& uris,
           std::size_t queue_limit = kDefaultQueueLimit);
  ~Recorder() override;  // stop()
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  void start() override;
  void set_device(std::size_t device, const DeviceInfo& info) override;
  void publish(std::size_t device, std::shared_ptr<const ReportBatch> batch) override;
  bool wants_raw() const override { return true; }
  void record_raw(std::size_t device, std::int64_t receive_ns, std::span<const std::uint8_t> bytes) override;
  /// Waits while the queue is over half full.
  bool wait_for_room(std::chrono::steady_clock::time_point deadline, const std::atomic<bool>& stop) override;
  void stop() override;

  /// Each device's recording directory, parallel to the device paths given.
  std::vector<std::string> directories() const;
  /// Entries dropped because the queue was full.
  std::uint64_t dropped() const;
  /// Entries waiting for the writer thread.
  std::size_t queued() const;

 private:
  struct Entry {
    std::size_t device = 0;
    std::shared_ptr<const ReportBatch> reports;  // or, when null, one raw chunk:
    std::int64_t receive_ns = 0;
    std::vector<std::uint8_t> raw;
  };
  /// Queues `entry` or, when full, counts it dropped.
  void push(Entry entry);
  void write_loop();
  void write(const Entry& entry);

  std::vector<std::unique_ptr<DeviceRecorder>> devices_;  // the writer thread's, once started
  std::size_t queue_limit_;
  mutable std::mutex mutex_;
  std::condition_variable work_cv_;  // the writer waits for entries
  std::condition_variable room_cv_;  // wait_for_room() waits for the writer
  std::deque<Entry> queue_;
  bool stopping_ = false;
  std::uint64_t dropped_ = 0;
  LogBudget drop_log_{1, std::chrono::seconds(10)};  // each line has the total so far
  std::thread writer_;
  bool stopped_ = false;
};

}  // namespace imud::daemon
