#pragma once
// Raw captures: the bytes a byte-stream device (a serial port) delivered, one record per read with
// the host time of the read, as `imud --record` writes them into DIR/<device>/raw.bin:
//
//   # imud raw capture: <device URI>; records: int64 receive_ns, uint32 length, bytes (LE)\n
//   [int64 receive_ns][uint32 n][n bytes] ...            (little-endian, receive_ns steady clock)
//
// `replay:FILE` of such a file (recognized by its header) decodes the bytes again with the
// protocol named in the header's URI (protocol=auto, or none: detected from the bytes), fed in the
// same reads with the same receive times, so it gives the samples the live device gave, to the
// nanosecond. Pacing by the receive times (`?speed=`, default 1, or `max`); `?loop=` is refused.
//
// The same source plays MAVLink telemetry logs (tlog.hpp), one frame per record.
// A capture that gives bytes but no samples says why (StreamDiagnosis) once, a few seconds of
// capture time in or at its end, in the log and in no_samples().

#include "imud/drivers/device_uri.hpp"
#include "imud/drivers/serial/sample_decoder.hpp"
#include "imud/drivers/serial/protocol_detector.hpp"
#include "imud/drivers/replay_source.hpp"
#include "imud/drivers/source.hpp"
#include "imud/drivers/stream_diagnosis.hpp"

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace imud::drivers {

inline constexpr std::string_view kRawCaptureMagic = "# imud raw capture: ";

/// The header line for a capture of the device opened from `uri_text`.
std::string raw_capture_header(const std::string& uri_text);
/// Appends one record.
void append_raw_record(std::vector<std::uint8_t>& out, std::int64_t receive_ns,
                       std::span<const std::uint8_t> bytes);
/// True if the file at `path` starts with the raw-capture header.
bool is_raw_capture(const std::string& path);

enum class CaptureFormat {
  imud_raw,  // the header and records above
  tlog,      // a MAVLink telemetry log (tlog.hpp)
};

class RawCaptureSource final : public Source {
 public:
  /// Throws std::invalid_argument for a file that is not a capture, a header whose URI has a bad
  /// protocol, or ?loop=1. A tlog is decoded as MAVLink with `protocol_options`.
  RawCaptureSource(std::string uri_text, const std::string& path, ReplayOptions options,
                   CaptureFormat format = CaptureFormat::imud_raw, const ProtocolOptions& protocol_options = {});
  ~RawCaptureSource() override;

  ReadStatus read(fusion::ImuSample& sample, std::chrono::milliseconds timeout) override;
  const std::string& uri() const override { return uri_; }
  std::string driver() const override;
  Pacing pacing() const override { return options_.speed ? Pacing::paced : Pacing::unpaced; }
  /// The device URI the capture was recorded from.
  const std::string& recorded_uri() const { return recorded_uri_; }
  /// Bytes after the last whole record (a capture cut short by a crash); counted, not decoded.
  std::size_t trailing_bytes() const { return trailing_bytes_; }
  const StreamDiagnosis* no_samples() const override { return diagnosis_ ? &*diagnosis_ : nullptr; }

 private:
  void diagnose_if_due(bool at_end);
  /// The next record into record_; false at the end of the file.
  bool next_record();
  bool pop(fusion::ImuSample& sample);

  std::string uri_;
  std::string path_;
  std::string recorded_uri_;
  ReplayOptions options_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_{nullptr, &std::fclose};
  ProtocolOptions protocol_options_;
  std::unique_ptr<SampleDecoder> decoder_;
  std::optional<ProtocolDetector> detector_;
  std::vector<std::uint8_t> record_;
  std::int64_t record_ns_ = 0;
  bool have_record_ = false;
  bool at_end_ = false;
  bool started_ = false;
  std::int64_t first_ns_ = 0;
  std::chrono::steady_clock::time_point wall_start_{};
  std::size_t trailing_bytes_ = 0;
  CaptureFormat format_;
  NoSampleWatch watch_;
  std::optional<StreamDiagnosis> diagnosis_;
};

/// `replay:FILE.tlog?speed=…&<MAVLink options>`: a RawCaptureSource of the tlog. Throws
/// std::invalid_argument for unknown parameters.
std::unique_ptr<Source> make_tlog_source(const DeviceUri& uri);

}  // namespace imud::drivers
