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
// Writes come from the device's reader thread; flush() comes from the event loop's timer at least
// once a second, so a crash loses at most a second, and a line cut short is dropped on replay.
// A write that fails (disk full, file system gone read-only, I/O error) ends the recording of that
// device, logged once with the reason: what was flushed before stays readable, and the device goes
// on streaming to clients. Nothing here throws after construction.

#include "imud/formats/euroc_csv.hpp"
#include "imud/formats/tum_trajectory.hpp"
#include "imud/fusion/estimate.hpp"
#include "imud/fusion/imu_sample.hpp"

#include <cstdint>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace imud::daemon {

/// A directory name for a device path: letters, digits, '-', '_' and '.' kept, the rest '_'.
std::string recording_dir_name(const std::string& device_path);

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
  std::mutex mutex_;
  std::string directory_;
  std::string uri_;
  std::unique_ptr<formats::EurocCsvWriter> samples_;
  std::unique_ptr<formats::TumWriter> estimates_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> raw_{nullptr, &std::fclose};
  std::vector<std::uint8_t> raw_record_;  // one record, reused
  bool raw_is_hid_text_ = false;          // raw.hidrec: the chunks are written as they come
  std::string raw_name_ = "raw.bin";

  /// Stops recording after a failed write (mutex_ held); `what` and errno say why.
  void fail(const std::string& what);
};

}  // namespace imud::daemon
