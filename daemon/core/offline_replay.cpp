#include "offline_replay.hpp"

#include "imud/drivers/device_uri.hpp"
#include "imud/drivers/open_source.hpp"
#include "imud/fusion/offline_smoother.hpp"

#include <chrono>
#include <limits>
#include <stdexcept>

namespace imud::daemon {

std::optional<OfflineReplay> OfflineReplay::open(const std::string& uri_text, const fusion::TrackerConfig& config) {
  const drivers::DeviceUri uri = drivers::parse_device_uri(uri_text);
  const auto offline = uri.params.find("offline");
  if (uri.scheme != "replay" || offline == uri.params.end() || offline->second != "1") return std::nullopt;
  // The same file and decoder options, once, as fast as it reads.
  std::string once = "replay:" + uri.path + "?speed=max";
  for (const auto& [key, value] : uri.params)
    if (key != "speed" && key != "loop" && key != "offline") once += "&" + key + "=" + value;
  const auto source = drivers::open_source(drivers::parse_device_uri(once));
  std::vector<fusion::ImuSample> samples;
  fusion::ImuSample s;
  while (true) {
    const auto status = source->read(s, std::chrono::milliseconds(100));
    if (status == drivers::ReadStatus::end) break;
    if (status == drivers::ReadStatus::sample) samples.push_back(s);
  }
  if (samples.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw std::invalid_argument("device '" + uri_text + "': too many samples for offline=1");
  fusion::OfflineParams params;
  params.tracker = config;
  params.tracker.initial_q_world_body.reset();  // the smoother starts from its backward pass
  OfflineReplay r;
  r.estimates_ = fusion::smooth_offline(samples, params);
  // Estimates come for the accepted samples in order, with their timestamps, which increase.
  r.estimate_at_.assign(samples.size(), -1);
  std::size_t e = 0;
  for (std::size_t k = 0; k < samples.size() && e < r.estimates_.size(); ++k) {
    if (samples[k].timestamp_ns != r.estimates_[e].timestamp_ns) continue;
    r.estimate_at_[k] = static_cast<std::int32_t>(e);
    ++e;
  }
  return r;
}

std::optional<fusion::Estimate> OfflineReplay::next(const std::optional<fusion::Estimate>& online) {
  if (estimate_at_.empty()) return online;
  const std::int32_t at = estimate_at_[position_];
  position_ = (position_ + 1) % estimate_at_.size();
  if (!online || at < 0) return online;
  fusion::Estimate e = estimates_[static_cast<std::size_t>(at)];
  e.timestamp_ns = online->timestamp_ns;
  e.status |= online->status & fusion::kStatusClockRestart;
  return e;
}

}  // namespace imud::daemon
