#include "imud/drivers/serial/serial_source.hpp"

#include "serial/skipped_fields.hpp"
#include "steady_now.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <stdexcept>
#include <thread>

namespace imud::drivers {

SerialSourceOptions parse_serial_options(const DeviceUri& uri) {
  SerialSourceOptions o;
  o.path = uri.path;
  for (const auto& [key, value] : uri.params)
    if (key != "baud" && key != "protocol" && key != "parity" && key != "stop_bits" && !is_protocol_option(key))
      throw std::invalid_argument("device '" + uri.text + "': unknown parameter '" + key +
                                  "' (known: baud, protocol, parity, stop_bits and the protocol options)");
  if (auto v = uri.param("baud")) {
    try {
      std::size_t used = 0;
      o.settings.baud = std::stoi(*v, &used);
      if (used != v->size() || o.settings.baud <= 0) throw std::invalid_argument("baud");
    } catch (const std::exception&) {
      throw std::invalid_argument("device '" + uri.text + "': baud=" + *v + " is not a positive integer");
    }
  }
  if (auto v = uri.param("parity")) {
    if (*v != "n" && *v != "e" && *v != "o")
      throw std::invalid_argument("device '" + uri.text + "': parity=" + *v + " (expected n, e or o)");
    o.settings.parity = (*v)[0];
  }
  if (auto v = uri.param("stop_bits")) {
    if (*v != "1" && *v != "2") throw std::invalid_argument("device '" + uri.text + "': stop_bits=" + *v + " (1 or 2)");
    o.settings.stop_bits = *v == "2" ? 2 : 1;
  }
  const std::string protocol = uri.param("protocol").value_or("auto");
  if (protocol != "auto") {
    o.protocol = find_serial_protocol(protocol);
    if (!o.protocol)
      throw std::invalid_argument("device '" + uri.text + "': protocol=" + protocol + " (known: " +
                                  serial_protocol_names() + ", auto)");
  }
  o.protocol_options = parse_protocol_options(uri);
  return o;
}

SerialSource::SerialSource(std::string uri_text, SerialSourceOptions options, Opener opener)
    : uri_(std::move(uri_text)), options_(std::move(options)), opener_(std::move(opener)), backoff_(options_.first_backoff, options_.max_backoff) {
  if (options_.protocol) {
    decoder_ = make_sample_decoder(*options_.protocol, options_.protocol_options);
    protocol_ = options_.protocol;
  }
}

std::string SerialSource::driver() const {
  const SerialProtocol* p = protocol_.load();
  return p ? std::string(p->name) : "serial";
}

std::string SerialSource::identity() const {
  return serial_identity(uri_, transport_ ? transport_->usb_port() : std::nullopt);
}

void SerialSource::try_open(std::chrono::steady_clock::time_point now) {
  try {
    transport_ = opener_(options_.path, options_.settings);
  } catch (const std::exception& e) {
    // One message per distinct problem, not one per retry.
    if (e.what() != last_error_) serial_log()->warn("{}: {}; retrying (up to every {} s)", uri_, e.what(),
                                                    std::chrono::duration<double>(options_.max_backoff).count());
    last_error_ = e.what();
    next_attempt_ = now + backoff_.next();
    return;
  }
  const auto usb = transport_->usb_port();
  serial_log()->info("{}: {} open{}{}", uri_, options_.path, opens_ > 0 ? " again" : "",
                     usb ? fmt::format(" (USB {:04x}:{:04x}{})", usb->vendor_id, usb->product_id,
                                       usb->serial_number.empty() ? ", no serial number" : ", serial " + usb->serial_number)
                         : std::string());
  last_error_.clear();
  backoff_.reset();
  ++opens_;
  connected_ = true;
  if (decoder_ && options_.protocol) decoder_->reset();
  if (!options_.protocol) {  // auto: detect afresh, a different device may have been plugged in
    decoder_.reset();
    detector_.emplace(options_.protocol_options);
    protocol_ = nullptr;
  }
  watch_.reset();
  diagnosis_.reset();
}

void SerialSource::watch_stream(std::size_t n, std::int64_t host_ns) {
  watch_.on_bytes(n, host_ns);
  if (watch_.due()) {
    diagnosis_ = diagnose_stream(decoder_.get(), detector_ ? &*detector_ : nullptr, watch_.bytes(), watch_.seconds(),
                                 options_.settings.baud);
    serial_log()->warn("{}: {}", uri_, diagnosis_->summary());
  }
  if (options_.protocol || !decoder_) return;
  // A detected protocol whose frames stopped validating: another device, another baud rate, or a
  // decision taken on bytes that only looked like frames. Detect again.
  const auto valid = decoder_->counters().valid_frames;
  if (valid != valid_frames_seen_) {
    valid_frames_seen_ = valid;
    bytes_since_valid_ = 0;
    last_valid_ns_ = host_ns;
    return;
  }
  bytes_since_valid_ += n;
  if (bytes_since_valid_ >= kRedetectBytes &&
      host_ns - last_valid_ns_ >= std::chrono::duration_cast<std::chrono::nanoseconds>(kRedetectAfter).count()) {
    serial_log()->warn("{}: no valid {} frame in the last {} bytes; detecting the protocol again", uri_,
                       decoder_->protocol().name, bytes_since_valid_);
    decoder_.reset();
    detector_.emplace(options_.protocol_options);
    protocol_ = nullptr;
  }
}

void SerialSource::lost(const std::string& why) {
  serial_log()->warn("{}: device gone ({}); reopening with backoff", uri_, why);
  transport_.reset();
  connected_ = false;
  last_error_.clear();
  backoff_.reset();
  next_attempt_ = std::chrono::steady_clock::now() + backoff_.first();
}

bool SerialSource::pop_sample(fusion::ImuSample& sample) {
  if (!decoder_) return false;
  if (!decoder_->next_sample(sample)) return false;
  watch_.on_sample();
  diagnosis_.reset();
  const auto& c = decoder_->counters();
  const auto errors = c.decode_errors + decoder_->framer_counters().bad_checksums;
  if (errors > last_reported_errors_ && error_log_.allow()) {
    const auto& last = decoder_->framer_counters().last_bad_frame;
    serial_log()->warn("{}: {} bad frames so far ({} bad checksums{}), dropped", uri_, errors,
                       decoder_->framer_counters().bad_checksums, last.empty() ? "" : "; the last: " + last);
    last_reported_errors_ = errors;
  }
  return true;
}

ReadStatus SerialSource::read(fusion::ImuSample& sample, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::array<std::uint8_t, 4096> buffer{};
  while (true) {
    if (pop_sample(sample)) return ReadStatus::sample;
    auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return ReadStatus::timeout;
    if (!transport_) {
      if (now >= next_attempt_) try_open(now);
      if (!transport_) {
        std::this_thread::sleep_until(std::min(deadline, next_attempt_));
        continue;
      }
    }
    const auto remaining = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now);
    std::size_t n = 0;
    try {
      n = transport_->read(buffer, std::max(remaining, std::chrono::milliseconds(1)));
    } catch (const TransportError& e) {
      lost(e.what());
      continue;
    }
    if (n == 0) continue;
    const auto bytes = std::span<const std::uint8_t>(buffer).first(n);
    const std::int64_t host_ns = steady_now_ns();
    if (raw_sink_) raw_sink_(host_ns, bytes);
    if (decoder_) {
      decoder_->feed(bytes, host_ns);
    } else if (detector_) {
      if (const SerialProtocol* p = detector_->feed(bytes, host_ns)) {
        decoder_ = detector_->take_decoder();
        detector_.reset();
        protocol_ = p;
        valid_frames_seen_ = decoder_->counters().valid_frames;
        bytes_since_valid_ = 0;
        last_valid_ns_ = host_ns;
        serial_log()->info("{}: protocol detected: {} after {} bytes", uri_, p->name, watch_.bytes() + n);
      }
    }
    watch_stream(n, host_ns);
  }
}

std::unique_ptr<Source> make_serial_source(const DeviceUri& uri) {
  return std::make_unique<SerialSource>(uri.text, parse_serial_options(uri));
}

}  // namespace imud::drivers
