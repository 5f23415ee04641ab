#include "imud/drivers/hid/hid_source.hpp"

#include "imud/drivers/hid/hidapi_device.hpp"
#include "steady_now.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <stdexcept>
#include <thread>

namespace imud::drivers::hid {

namespace {

std::shared_ptr<spdlog::logger> hid_log() {
  static auto l = spdlog::get("hid") ? spdlog::get("hid") : spdlog::default_logger();
  return l;
}

std::string known_decoders() {
  std::string s;
  for (const auto& d : hid_drivers()) s += (s.empty() ? "" : ", ") + std::string(d.name);
  return s;
}

}  // namespace

HidSourceOptions parse_hid_options(const DeviceUri& uri) {
  HidSourceOptions o;
  for (const auto& [key, value] : uri.params)
    if (key != "decoder")
      throw std::invalid_argument("device '" + uri.text + "': unknown parameter '" + key + "' (known: decoder)");
  o.target = parse_hid_target(uri.text, uri.path);
  if (auto d = uri.param("decoder")) {
    if (!find_hid_driver(*d))
      throw std::invalid_argument("device '" + uri.text + "': decoder=" + *d + " (known: " + known_decoders() + ")");
    o.decoder = *d;
  }
  return o;
}

HidSource::HidSource(std::string uri_text, HidSourceOptions options, Opener opener)
    : uri_(std::move(uri_text)), options_(std::move(options)), opener_(std::move(opener)), backoff_(options_.first_backoff, options_.max_backoff) {}

std::string HidSource::driver() const {
  const HidDriver* d = driver_.load();
  return d ? std::string(d->name) : "hid";
}

std::string HidSource::identity() const {
  if (device_ && !device_->info().serial_number.empty()) return stable_uri(device_->info());
  return uri_;
}

HidSourceCounters HidSource::counters() const {
  const std::lock_guard lock(counters_mutex_);
  return counters_;
}

void HidSource::open_failed(const std::string& why, std::chrono::steady_clock::time_point now) {
  // One message per distinct problem, not one per retry.
  if (why != last_error_)
    hid_log()->warn("{}: {}; retrying (up to every {} s)", uri_, why,
                    std::chrono::duration<double>(options_.max_backoff).count());
  last_error_ = why;
  device_.reset();
  decoder_.reset();
  next_attempt_ = now + backoff_.next();
}

void HidSource::try_open(std::chrono::steady_clock::time_point now) {
  try {
    device_ = opener_(options_.target);
  } catch (const std::exception& e) {  // TransportError, HidPermissionError, or hidapi failing to start
    open_failed(e.what(), now);
    return;
  }
  if (recording_) {
    recording_->opened(device_->info());
    device_ = recording_device(std::move(device_), *recording_);
  }
  const HidDeviceInfo& info = device_->info();
  const HidDriver* driver = nullptr;
  if (options_.decoder) {
    driver = find_hid_driver(*options_.decoder);
  } else {
    const auto match = match_hid_driver(info);
    if (!match.driver) {
      open_failed(info.path + " (" + info.product + "): no decoder claims it (" + match.reason + ")", now);
      return;
    }
    driver = match.driver;
  }
  try {
    decoder_ = driver->make(info);
    const auto notes = decoder_->start(*device_);
    hid_log()->info("{}: {} ({}) open{} with decoder {}", uri_, info.path, info.product, opens_ > 0 ? " again" : "",
                    driver->name);
    for (const auto& n : notes) hid_log()->info("{}: {}", uri_, n);
  } catch (const TransportError& e) {
    open_failed(e.what(), now);
    return;
  } catch (const std::exception& e) {  // a descriptor the forced decoder cannot read
    open_failed(info.path + ": " + e.what(), now);
    return;
  }
  driver_ = driver;
  last_error_.clear();
  backoff_.reset();
  ++opens_;
  connected_ = true;
}

void HidSource::set_raw_sink(RawSink sink) {
  recording_ = sink ? std::make_unique<HidRecordingWriter>(std::move(sink), uri_) : nullptr;
}

void HidSource::lost(const std::string& why) {
  hid_log()->warn("{}: device gone ({}); reopening with backoff", uri_, why);
  if (recording_) recording_->gone();
  device_.reset();
  decoder_.reset();
  connected_ = false;
  last_error_.clear();
  backoff_.reset();
  next_attempt_ = std::chrono::steady_clock::now() + backoff_.first();
}

void HidSource::count(DecodeError e) {
  HidSourceCounters c;
  {
    const std::lock_guard lock(counters_mutex_);
    switch (e) {
      case DecodeError::truncated: ++counters_.truncated; break;
      case DecodeError::oversized: ++counters_.oversized; break;
      case DecodeError::bad_checksum: ++counters_.bad_checksum; break;
      case DecodeError::unsupported_message: ++counters_.other_reports; break;
      default: ++counters_.other_errors; break;
    }
    c = counters_;
  }
  if (c.errors() > last_reported_errors_ && error_log_.allow()) {
    hid_log()->warn("{}: {} bad reports so far, dropped ({} truncated, {} oversized, {} bad CRC, {} other); last: {}",
                    uri_, c.errors(), c.truncated, c.oversized, c.bad_checksum, c.other_errors, to_string(e));
    last_reported_errors_ = c.errors();
  }
}

ReadStatus HidSource::read(fusion::ImuSample& sample, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return ReadStatus::timeout;
    if (!device_) {
      if (now >= next_attempt_) try_open(now);
      if (!device_) {
        std::this_thread::sleep_until(std::min(deadline, next_attempt_));
        continue;
      }
    }
    // The rest of a report that carried several samples comes before the next report.
    if (decoder_->next_sample(sample)) {
      const std::lock_guard lock(counters_mutex_);
      ++counters_.samples;
      return ReadStatus::sample;
    }
    const auto remaining = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now);
    std::size_t n = 0;
    try {
      n = device_->read_input_report(buffer_, std::max(remaining, std::chrono::milliseconds(1)));
    } catch (const TransportError& e) {
      lost(e.what());
      continue;
    }
    if (n == 0) continue;
    // A recording device has written the report with this time already (recording_device()).
    const std::int64_t host_ns = device_->receive_ns_of_last_report().value_or(steady_now_ns());
    {
      const std::lock_guard lock(counters_mutex_);
      ++counters_.reports;
    }
    const auto r = decoder_->decode(std::span<const std::uint8_t>(buffer_).first(n), host_ns, sample);
    if (!r) {
      count(r.error());
      continue;
    }
    if (!*r) continue;
    {
      const std::lock_guard lock(counters_mutex_);
      ++counters_.samples;
    }
    return ReadStatus::sample;
  }
}

std::unique_ptr<Source> make_hid_source(const DeviceUri& uri) {
  return std::make_unique<HidSource>(uri.text, parse_hid_options(uri), open_hid_target);
}

std::vector<std::string> expand_hid_auto(const DeviceUri& uri) {
  if (uri.scheme != "hid" || uri.path != "auto") return {uri.text};
  std::vector<std::string> out;
  const auto question = uri.text.find('?');
  const std::string query = question == std::string::npos ? "" : uri.text.substr(question);
  for (const auto& d : resolve_target(HidTarget{}, enumerate_hid_devices())) out.push_back(stable_uri(d) + query);
  return out;
}

}  // namespace imud::drivers::hid
