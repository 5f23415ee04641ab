#include "imud/drivers/raw_capture.hpp"

#include "imud/drivers/serial/serial_source.hpp"
#include "imud/drivers/tlog.hpp"

#include <spdlog/spdlog.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace imud::drivers {

namespace {

constexpr std::string_view kRecordsNote = "; records: int64 receive_ns, uint32 length, bytes (LE)";
constexpr std::uint32_t kMaxRecordBytes = 1u << 24;  // a read is at most a few KiB; more is corruption

std::shared_ptr<spdlog::logger> replay_log() {
  static auto l = spdlog::get("replay") ? spdlog::get("replay") : spdlog::default_logger();
  return l;
}

}  // namespace

std::string raw_capture_header(const std::string& uri_text) {
  return std::string(kRawCaptureMagic) + uri_text + std::string(kRecordsNote) + "\n";
}

void append_raw_record(std::vector<std::uint8_t>& out, std::int64_t receive_ns,
                       std::span<const std::uint8_t> bytes) {
  const auto t = static_cast<std::uint64_t>(receive_ns);
  const auto n = static_cast<std::uint32_t>(bytes.size());
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(t >> (8 * i)));
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(n >> (8 * i)));
  out.insert(out.end(), bytes.begin(), bytes.end());
}

bool is_raw_capture(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) return false;
  char head[kRawCaptureMagic.size()];
  return std::fread(head, 1, sizeof head, f.get()) == sizeof head &&
         std::string_view(head, sizeof head) == kRawCaptureMagic;
}

std::unique_ptr<Source> make_tlog_source(const DeviceUri& uri) {
  DeviceUri replay = uri;
  replay.params.clear();
  for (const auto& [key, value] : uri.params)
    if (!is_protocol_option(key)) replay.params.emplace(key, value);
  return std::make_unique<RawCaptureSource>(uri.text, uri.path, parse_replay_options(replay), CaptureFormat::tlog,
                                            parse_protocol_options(uri));
}

RawCaptureSource::RawCaptureSource(std::string uri_text, const std::string& path, ReplayOptions options,
                                   CaptureFormat format, const ProtocolOptions& protocol_options)
    : uri_(std::move(uri_text)), path_(path), options_(options), protocol_options_(protocol_options), format_(format) {
  if (options_.loop)
    throw std::invalid_argument("device '" + uri_ + "': loop=1 is not supported for raw captures");
  file_.reset(std::fopen(path.c_str(), "rb"));
  if (!file_)  // not a mistake in the configuration: a file that is not there (yet) is retried
    throw std::runtime_error("device '" + uri_ + "': cannot open " + path + ": " + std::strerror(errno));
  if (format_ == CaptureFormat::tlog) {
    decoder_ = make_sample_decoder("mavlink", protocol_options_);
    return;
  }
  std::string header;
  int c = std::fgetc(file_.get());
  for (; c != EOF && c != '\n' && header.size() < 4096; c = std::fgetc(file_.get())) header.push_back(static_cast<char>(c));
  if (!header.starts_with(kRawCaptureMagic))
    throw std::invalid_argument("device '" + uri_ + "': " + path + " is not a raw capture (no '" +
                                std::string(kRawCaptureMagic) + "' header)");
  // A header without its end (a file cut within its first line) would hand a piece of the URI
  // to the URI parser, and its complaint would not say what is wrong.
  const auto note = header.rfind(kRecordsNote);
  if (c != '\n' || note == std::string::npos || note + kRecordsNote.size() != header.size())
    throw std::invalid_argument("device '" + uri_ + "': " + path + ": the raw capture's header is cut short or damaged (" +
                                std::to_string(header.size()) + " bytes without its end)");
  recorded_uri_ =
      header.substr(kRawCaptureMagic.size(),
                    note == std::string::npos ? std::string::npos : note - kRawCaptureMagic.size());
  // The protocol and its options as the live device was opened with them.
  const SerialProtocol* protocol = nullptr;
  const DeviceUri recorded = parse_device_uri(recorded_uri_);
  if (recorded.scheme == "serial") {
    const SerialSourceOptions serial = parse_serial_options(recorded);
    protocol = serial.protocol;
    protocol_options_ = serial.protocol_options;
  }
  if (protocol)
    decoder_ = make_sample_decoder(*protocol, protocol_options_);
  else
    detector_.emplace(protocol_options_);
}

RawCaptureSource::~RawCaptureSource() = default;

std::string RawCaptureSource::driver() const {
  return decoder_ ? std::string(decoder_->protocol().name) : std::string("replay");
}

bool RawCaptureSource::next_record() {
  if (format_ == CaptureFormat::tlog) return read_tlog_record(file_.get(), record_, record_ns_, trailing_bytes_);
  std::uint8_t head[12];
  const std::size_t got = std::fread(head, 1, sizeof head, file_.get());
  if (got == 0) return false;
  std::uint64_t t = 0;
  std::uint32_t n = 0;
  for (int i = 0; i < 8; ++i) t |= static_cast<std::uint64_t>(head[i]) << (8 * i);
  for (int i = 0; i < 4; ++i) n |= static_cast<std::uint32_t>(head[8 + i]) << (8 * i);
  if (got < sizeof head || n > kMaxRecordBytes) {
    trailing_bytes_ += got;
    return false;
  }
  record_.resize(n);
  const std::size_t body = std::fread(record_.data(), 1, n, file_.get());
  if (body < n) {  // cut short by a crash: what is there of the last record is not decoded
    trailing_bytes_ += sizeof head + body;
    return false;
  }
  record_ns_ = static_cast<std::int64_t>(t);
  return true;
}

bool RawCaptureSource::pop(fusion::ImuSample& sample) {
  if (!decoder_ || !decoder_->next_sample(sample)) return false;
  watch_.on_sample();
  diagnosis_.reset();
  return true;
}

void RawCaptureSource::diagnose_if_due(bool at_end) {
  // At the end of a short capture that never gave a sample, say so then.
  if (!watch_.due() && !(at_end && !watch_.samples_seen() && watch_.bytes() > 0 && !diagnosis_)) return;
  diagnosis_ = diagnose_stream(decoder_.get(), detector_ ? &*detector_ : nullptr, watch_.bytes(), watch_.seconds(),
                               std::nullopt);
  replay_log()->warn("{}: {}", uri_, diagnosis_->summary());
}

ReadStatus RawCaptureSource::read(fusion::ImuSample& sample, std::chrono::milliseconds timeout) {
  while (true) {
    if (pop(sample)) return ReadStatus::sample;
    if (!have_record_) {
      if (at_end_ || !next_record()) {
        if (!at_end_ && trailing_bytes_ > 0)
          replay_log()->warn("{}: {} bytes after the last whole record ignored (capture cut short)", uri_,
                             trailing_bytes_);
        if (!at_end_) diagnose_if_due(true);
        at_end_ = true;
        return ReadStatus::end;
      }
      have_record_ = true;
    }
    if (options_.speed) {
      // A read is released at the wall time its bytes arrived at, relative to the first one.
      const auto now = std::chrono::steady_clock::now();
      if (!started_) {
        started_ = true;
        first_ns_ = record_ns_;
        wall_start_ = now;
      }
      const auto due = wall_start_ + std::chrono::nanoseconds(static_cast<std::int64_t>(
                                         static_cast<double>(record_ns_ - first_ns_) / *options_.speed));
      if (due - now > timeout) {
        if (timeout.count() > 0) std::this_thread::sleep_for(timeout);
        return ReadStatus::timeout;
      }
      if (due > now) std::this_thread::sleep_until(due);
    }
    have_record_ = false;
    if (decoder_) {
      decoder_->feed(record_, record_ns_);
    } else if (detector_) {
      if (const SerialProtocol* p = detector_->feed(record_, record_ns_)) {
        decoder_ = detector_->take_decoder();
        detector_.reset();
        replay_log()->info("{}: protocol detected: {}", uri_, p->name);
      }
    }
    watch_.on_bytes(record_.size(), record_ns_);
    diagnose_if_due(false);
  }
}

}  // namespace imud::drivers
