#include "imud/drivers/sim_source.hpp"

#include "imud/sim/builtin_scenarios.hpp"
#include "imud/sim/simulation.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace imud::drivers {

namespace {

bool flag(const DeviceUri& uri, const std::string& key, const std::string& text) {
  if (text == "1" || text == "true") return true;
  if (text == "0" || text == "false") return false;
  throw std::invalid_argument("device '" + uri.text + "': " + key + " must be 0 or 1, got '" + text + "'");
}

}  // namespace

SimSourceOptions parse_sim_options(const DeviceUri& uri) {
  SimSourceOptions o;
  for (const auto& [key, value] : uri.params) {
    if (key == "speed") {
      o.speed = value == "max" ? std::nullopt : uri.number(key, kPlaybackSpeedRange);
    } else if (key == "rate") {
      o.rate_hz = uri.number(key, sim::kImuRateRange_Hz);
    } else if (key == "seed") {
      std::uint64_t seed = 0;
      const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), seed);
      if (ec != std::errc{} || end != value.data() + value.size())
        throw std::invalid_argument("device '" + uri.text + "': seed must be an integer >= 0, got '" + value + "'");
      o.seed = seed;
    } else if (key == "ideal") {
      o.ideal = flag(uri, key, value);
    } else if (key == "duration") {
      o.duration_s = uri.number(key, sim::kScenarioDurationRange_s);
    } else if (key == "burst_ms") {
      o.burst = std::chrono::milliseconds(*uri.integer(key, formats::closed(0, 1000)));
    } else {
      throw std::invalid_argument("device '" + uri.text + "': unknown parameter '" + key +
                                  "' (known: speed, rate, seed, ideal, duration, burst_ms)");
    }
  }
  return o;
}

SimSource::SimSource(std::string uri_text, sim::Scenario scenario, const SimSourceOptions& options)
    : uri_(std::move(uri_text)),
      speed_(options.speed),
      burst_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(options.burst)) {
  if (options.rate_hz) scenario.imu.rate_hz = *options.rate_hz;
  if (options.seed) scenario.imu.seed = *options.seed;
  if (options.ideal) scenario.imu.ideal = true;
  if (options.duration_s) scenario.duration_ns = static_cast<std::int64_t>(std::llround(*options.duration_s * 1e9));
  sim_ = std::make_unique<sim::Simulation>(std::move(scenario));
}

SimSource::~SimSource() = default;

ReadStatus SimSource::read(fusion::ImuSample& sample, std::chrono::milliseconds timeout) {
  if (!pending_) {
    pending_ = sim_->advance_to_next_imu_sample();
    if (!pending_) return ReadStatus::end;
  }
  if (speed_) {
    // Simulator time t is due at wall_start_ + t / speed.
    const auto now = std::chrono::steady_clock::now();
    if (!started_) {
      started_ = true;
      wall_start_ = now;
    }
    const auto offset = std::chrono::nanoseconds(
        static_cast<std::int64_t>(std::llround(static_cast<double>(pending_->timestamp_ns) / *speed_)));
    auto due_offset = std::chrono::duration_cast<std::chrono::steady_clock::duration>(offset);
    // Released at the first burst tick at or after it is due (see the header).
    if (burst_.count() > 0)
      due_offset = (due_offset + burst_ - std::chrono::steady_clock::duration(1)) / burst_ * burst_;
    const auto due = wall_start_ + due_offset;
    if (due - now > timeout) {
      if (timeout.count() > 0) std::this_thread::sleep_for(timeout);
      return ReadStatus::timeout;
    }
    if (due > now) std::this_thread::sleep_until(due);
  }
  sample = *pending_;
  pending_.reset();
  return ReadStatus::sample;
}

std::unique_ptr<Source> make_sim_source(const DeviceUri& uri) {
  if (uri.scheme != "sim") throw std::invalid_argument("device '" + uri.text + "': not a sim: URI");
  const SimSourceOptions options = parse_sim_options(uri);
  const bool is_file = uri.path.size() > 5 && uri.path.ends_with(".toml");
  if (!is_file && !sim::builtin_scenario_toml(uri.path)) {
    std::string list;
    for (const auto& n : sim::builtin_scenario_names()) list += (list.empty() ? "" : ", ") + n;
    throw std::invalid_argument("device '" + uri.text + "': no built-in scenario '" + uri.path +
                                "' (built-ins: " + list + "; or give a FILE.toml)");
  }
  sim::Scenario scenario = is_file ? sim::load_scenario_file(uri.path) : sim::builtin_scenario(uri.path);
  return std::make_unique<SimSource>(uri.text, std::move(scenario), options);
}

}  // namespace imud::drivers
